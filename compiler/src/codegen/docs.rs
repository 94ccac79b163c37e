//! The spec's own texts (values as the user wrote them) for the generated doc comments.
//!
//! Each field is the source text of one model value; an empty string means the value was not
//! written (a default, or a term a planner added), and the docs then show the SI value only.

use proc_macro2::TokenStream;
use quote::quote;
use sagnac_runtime::model::{GyroModel, Scene};

use super::options::Options;
use crate::ir::{self, Ir, Quantity};

/// Source texts of the model values, for doc comments.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Docs {
    /// The spec file as named in diagnostics.
    pub file: String,
    /// The spec's `description`, if any.
    pub description: Option<String>,
    /// Source text of `datasheet.range`.
    pub range: String,
    /// Source text of `datasheet.scale_factor`.
    pub scale_factor: String,
    /// Source text of the quantization noise `Q` (empty when absent).
    pub quantization: String,
    /// Source text of the angle random walk `N`.
    pub arw: String,
    /// Source text of the bias instability `B`.
    pub bias_instability: String,
    /// Source text of the bias-instability τ window.
    pub bias_instability_window: String,
    /// Source text of the rate random walk `K`.
    pub rrw: String,
    /// Source text of the rate ramp `R`.
    pub rate_ramp: String,
    /// Per GM term (spec order): (σ text, correlation-time text).
    pub gauss_markov: Vec<(String, String)>,
    /// Source text of the turn-on bias 1σ.
    pub turn_on_bias: String,
    /// Source text of the turn-on scale-factor 1σ.
    pub turn_on_scale_factor: String,
    /// Source text of the warm-up time constant.
    pub warmup_time_constant: String,
    /// Source text of the thermal reference temperature.
    pub reference: String,
    /// Source text of the calibrated temperature range.
    pub calibrated_range: String,
    /// Source text of the polynomial b_T(dT).
    pub bias_t: String,
    /// Source text of the polynomial b_Ṫ(Ṫ).
    pub bias_tdot: String,
    /// Source text of the polynomial ΔS_T(dT).
    pub sf_t: String,
    /// Source text of the polynomial ΔS_Ṫ(Ṫ).
    pub sf_tdot: String,
    /// Source text of the ADC resolution (LSB).
    pub adc_resolution: String,
    /// Source text of the bandwidth-filter corner.
    pub filter: String,
    /// The built-in scene, if one was asked for.
    pub scene: Option<SceneDocs>,
}

/// Source texts of a scene.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SceneDocs {
    /// Source text of the scene's sample rate.
    pub sample_rate: String,
    /// Source text of the scene's duration.
    pub duration: String,
    /// One line describing the rate profile as written.
    pub rate: String,
    /// One line describing the ambient profile as written.
    pub ambient: String,
}

fn t(q: &Quantity) -> String {
    one_line(&q.text)
}

fn ot(q: &Option<Quantity>) -> String {
    q.as_ref().map(t).unwrap_or_default()
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

impl Docs {
    /// Texts of `ir`, with those of `scene` (if it names one of its scenes).
    pub fn from_ir(ir: &Ir, scene: Option<&str>) -> Self {
        let m = &ir.model;
        let n = &m.noise;
        let th = m.thermal.as_ref();
        let tt = |f: fn(&ir::Thermal) -> String| th.map(f).unwrap_or_default();
        Docs {
            file: ir.file.clone(),
            description: ir.description.clone(),
            range: t(&ir.datasheet.range),
            scale_factor: t(&ir.datasheet.scale_factor),
            quantization: ot(&n.quantization),
            arw: ot(&n.arw),
            bias_instability: n
                .bias_instability
                .as_ref()
                .map(|b| t(&b.value))
                .unwrap_or_default(),
            bias_instability_window: n
                .bias_instability
                .as_ref()
                .map(|b| one_line(&b.window.text))
                .unwrap_or_default(),
            rrw: ot(&n.rrw),
            rate_ramp: ot(&n.rate_ramp),
            gauss_markov: n
                .gauss_markov
                .iter()
                .map(|g| (t(&g.sigma), t(&g.correlation_time)))
                .collect(),
            turn_on_bias: ot(&m.turn_on.bias),
            turn_on_scale_factor: ot(&m.turn_on.scale_factor),
            warmup_time_constant: tt(|x| t(&x.warmup_time_constant)),
            reference: tt(|x| t(&x.reference)),
            calibrated_range: tt(|x| one_line(&x.calibrated_range.text)),
            bias_t: tt(|x| one_line(&x.bias_t.text)),
            bias_tdot: tt(|x| one_line(&x.bias_tdot.text)),
            sf_t: tt(|x| one_line(&x.sf_t.text)),
            sf_tdot: tt(|x| one_line(&x.sf_tdot.text)),
            adc_resolution: ot(&m.output.adc_resolution),
            filter: ot(&m.output.filter),
            scene: scene.and_then(|name| ir.scenes.iter().find(|s| s.name == name).map(scene_docs)),
        }
    }
}

fn scene_docs(s: &ir::Scene) -> SceneDocs {
    let rate = match &s.rate {
        ir::RateProfile::Static => "static (0)".to_owned(),
        ir::RateProfile::Constant(q) => format!("constant {}", t(q)),
        ir::RateProfile::Steps { dwell, rates } => {
            let r: Vec<String> = rates.iter().map(t).collect();
            format!(
                "steps of {} through [{}], repeating",
                t(dwell),
                r.join(", ")
            )
        }
        ir::RateProfile::Sinusoid { offset, components } => {
            let c: Vec<String> = components
                .iter()
                .map(|c| {
                    let phase = if c.phase.text.is_empty() {
                        String::new()
                    } else {
                        format!(", phase {}", t(&c.phase))
                    };
                    format!("{} at {}{phase}", t(&c.amplitude), t(&c.frequency))
                })
                .collect();
            format!("sinusoid: offset {} + {}", t(offset), c.join(" + "))
        }
        ir::RateProfile::Table(tb) => format!("table from {} ({} points)", tb.file, tb.t_s.len()),
    };
    let ambient = match &s.ambient {
        ir::AmbientProfile::Constant(q) => format!("constant {}", t(q)),
        ir::AmbientProfile::Ramp {
            from,
            to,
            start,
            over,
        } => {
            let start = if start.text.is_empty() {
                String::new()
            } else {
                format!(" starting at {}", t(start))
            };
            let over = if over.text.is_empty() {
                format!("{:.4e} s", over.si)
            } else {
                t(over)
            };
            format!("ramp from {} to {} over {over}{start}", t(from), t(to))
        }
        ir::AmbientProfile::SoakCycle {
            low,
            high,
            soak,
            ramps,
        } => {
            let r: Vec<String> = ramps.iter().map(t).collect();
            format!(
                "soak cycle between {} and {}, soaks of {}, ramps [{}]",
                t(low),
                t(high),
                t(soak),
                r.join(", ")
            )
        }
        ir::AmbientProfile::Table(tb) => {
            format!("table from {} ({} points)", tb.file, tb.t_s.len())
        }
    };
    SceneDocs {
        sample_rate: t(&s.sample_rate),
        duration: t(&s.duration),
        rate,
        ambient,
    }
}

/// `label = text (SI)` or `label = SI` for a value without source text.
pub fn value(label: &str, text: &str, si: f64, unit: &str) -> String {
    let si = if unit.is_empty() {
        format!("{si:.4e}")
    } else {
        format!("{si:.4e} {unit}")
    };
    if text.is_empty() {
        format!("{label} = {si}")
    } else {
        format!("{label} = {text} ({si})")
    }
}

/// Doc lines wrap here (prettyplease does not wrap comments).
const WIDTH: usize = 92;

/// Wrap one doc line at word boundaries; list items (`- `) continue indented.
fn wrap(line: &str) -> Vec<String> {
    if line.chars().count() <= WIDTH {
        return vec![line.to_owned()];
    }
    let indent = if line.starts_with("- ") { "  " } else { "" };
    let mut out = Vec::new();
    let mut cur = String::new();
    for word in line.split(' ') {
        let len = cur.chars().count();
        if len > 0 && len + 1 + word.chars().count() > WIDTH {
            out.push(std::mem::take(&mut cur));
            cur.push_str(indent);
        } else if len > 0 {
            cur.push(' ');
        }
        cur.push_str(word);
    }
    out.push(cur);
    out
}

/// Doc attributes, one per line (prettyplease prints each as a `///` comment).
pub fn attrs<S: AsRef<str>>(lines: &[S]) -> Vec<TokenStream> {
    doc_lines(lines, |text| quote!(#[doc = #text]))
}

/// Inner doc attributes (`#![doc = "…"]`), one per line, for a file's own docs.
pub fn attrs_inner<S: AsRef<str>>(lines: &[S]) -> Vec<TokenStream> {
    doc_lines(lines, |text| quote!(#![doc = #text]))
}

/// Each line wrapped and given a leading space (none when empty), then made an attribute by
/// `attr`. Control characters (a newline in a gyro or scene name) are escaped: one doc line
/// stays one line, whatever prints the attribute.
fn doc_lines<S: AsRef<str>>(lines: &[S], attr: impl Fn(String) -> TokenStream) -> Vec<TokenStream> {
    lines
        .iter()
        .flat_map(|l| wrap(&super::names::comment_safe(l.as_ref())))
        .map(|l| {
            let text = if l.is_empty() {
                String::new()
            } else {
                format!(" {l}")
            };
            attr(text)
        })
        .collect()
}

/// The module's doc comment: what it is, from which spec, and the scene if one is built in.
pub fn module_doc(
    model: &GyroModel,
    scene: Option<&Scene>,
    docs: &Docs,
    opts: &Options,
) -> Vec<TokenStream> {
    let mut lines = vec![format!(
        "The {} gyro, generated by sagnac {} from `{}`.",
        model.name,
        env!("CARGO_PKG_VERSION"),
        opts.spec_label
    )];
    if let Some(d) = &docs.description {
        lines.push(String::new());
        lines.push(one_line(d));
    }
    lines.push(String::new());
    if opts.simulator {
        lines.push(
            "`Simulator` is the paper's error model with every constant folded in (bit-identical \
             to the runtime's generic model for the same seed and inputs); `Compensator` inverts \
             it (`no_std`)."
                .to_owned(),
        );
    } else {
        lines.push("Compensator only (`no_std`): ω′ = (u − S0·b′(T,Ṫ)) / S′(T,Ṫ).".to_owned());
    }
    if let Some(s) = scene {
        lines.push(String::new());
        lines.push(format!(
            "Scene `{}` is built into the simulator: {}.",
            s.name,
            scene_line(s, docs.scene.as_ref())
        ));
        if opts.plan {
            lines.push(String::new());
            lines.push(
                "The simulator is the scene's planned model (`sagnac plan`); the compensator \
                 keeps the model the spec states, thermal terms included."
                    .to_owned(),
            );
        }
    }
    lines.push(String::new());
    lines.push("Units are SI throughout: rad, s, K, V.".to_owned());
    attrs(&lines)
}

/// `100 Hz for 24 h, rate static, ambient constant 20 degC, seed 1`.
pub fn scene_line(s: &Scene, d: Option<&SceneDocs>) -> String {
    let fallback = SceneDocs::default();
    let d = d.unwrap_or(&fallback);
    let or = |text: &str, si: f64, unit: &str| {
        if text.is_empty() {
            format!("{si:.4e} {unit}")
        } else {
            text.to_owned()
        }
    };
    let mut out = format!(
        "{} for {}",
        or(&d.sample_rate, s.sample_rate_hz, "Hz"),
        or(&d.duration, s.duration_s, "s")
    );
    if !d.rate.is_empty() {
        out.push_str(&format!(", rate {}", d.rate));
    }
    if !d.ambient.is_empty() {
        out.push_str(&format!(", ambient {}", d.ambient));
    }
    out.push_str(&format!(", seed {}", s.seed));
    out
}

/// Every `#[doc = "…"]` / `#![doc = "…"]` in `tokens` made one line (control characters
/// escaped): the last pass over generated code, so no name or text from a spec can end a doc
/// comment and start code, whichever printer (prettyplease or rustc) lays it out.
pub(crate) fn one_line_docs(tokens: TokenStream) -> TokenStream {
    use proc_macro2::{Delimiter, Group, Literal, TokenTree};
    tokens
        .into_iter()
        .map(|tt| match tt {
            TokenTree::Group(g) => {
                let inner: Vec<TokenTree> = g.stream().into_iter().collect();
                let stream = match inner.as_slice() {
                    [
                        TokenTree::Ident(id),
                        TokenTree::Punct(eq),
                        TokenTree::Literal(lit),
                    ] if g.delimiter() == Delimiter::Bracket
                        && id == "doc"
                        && eq.as_char() == '=' =>
                    {
                        match syn::parse2::<syn::LitStr>(TokenTree::Literal(lit.clone()).into()) {
                            Ok(text) => {
                                let mut safe =
                                    Literal::string(&super::names::comment_safe(&text.value()));
                                safe.set_span(lit.span());
                                let (id, eq) = (id.clone(), eq.clone());
                                quote!(#id #eq #safe)
                            }
                            Err(_) => g.stream(),
                        }
                    }
                    _ => one_line_docs(g.stream()),
                };
                let mut out = Group::new(g.delimiter(), stream);
                out.set_span(g.span());
                TokenTree::Group(out)
            }
            other => other,
        })
        .collect()
}
