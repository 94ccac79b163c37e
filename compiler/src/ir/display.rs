//! [`Ir`]'s printed form: a stable, line-oriented text for snapshots (see the module docs
//! of [`crate::ir`]).

use std::fmt::{self, Write as _};

use super::{
    AmbientProfile, BiasConvention, Datasheet, Interval, Ir, Model, Poly, Quantity, RateProfile,
    Scene, Table,
};

fn num(x: f64) -> String {
    format!("{x:e}")
}

fn src_note(text: &str) -> String {
    if text.is_empty() {
        "  # default".to_owned()
    } else {
        format!("  # {}", text.replace('\n', " "))
    }
}

struct Out {
    s: String,
}

impl Out {
    fn line(&mut self, indent: usize, text: &str) {
        let _ = writeln!(self.s, "{:indent$}{text}", "", indent = indent * 2);
    }
    fn q(&mut self, indent: usize, key: &str, q: &Quantity, unit: &str) {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        self.line(
            indent,
            &format!("{key} = {}{unit}{}", num(q.si), src_note(&q.text)),
        );
    }
    fn oq(&mut self, indent: usize, key: &str, q: &Option<Quantity>, unit: &str) {
        match q {
            Some(q) => self.q(indent, key, q, unit),
            None => self.line(indent, &format!("{key} = none")),
        }
    }
    fn interval(&mut self, indent: usize, key: &str, r: &Interval, unit: &str) {
        self.line(
            indent,
            &format!(
                "{key} = {} .. {} {unit}{}",
                num(r.lo),
                num(r.hi),
                src_note(&r.text)
            ),
        );
    }
    fn poly(&mut self, indent: usize, key: &str, p: &Poly, units: &[&str]) {
        let terms: Vec<String> = p
            .coeffs
            .iter()
            .zip(units)
            .map(|(c, u)| {
                if u.is_empty() {
                    num(*c)
                } else {
                    format!("{} {u}", num(*c))
                }
            })
            .collect();
        self.line(
            indent,
            &format!("{key} = [{}]{}", terms.join(", "), src_note(&p.text)),
        );
    }
    /// A scene profile's name, then its named quantities one level deeper.
    fn block(&mut self, name: &str, items: &[(&str, &Quantity, &str)]) {
        self.line(1, name);
        for (key, q, unit) in items {
            self.q(2, key, q, unit);
        }
    }
    fn table(&mut self, indent: usize, t: &Table, unit: &str) {
        self.line(
            indent,
            &format!("table {:?}: {} points", t.file, t.t_s.len()),
        );
        // Long tables: the first and last points are enough to pin the conversion.
        const SHOWN: usize = 20;
        let n = t.t_s.len();
        for (i, (tt, v)) in t.t_s.iter().zip(&t.values).enumerate() {
            if n > 2 * SHOWN && i == SHOWN {
                self.line(indent + 1, &format!("… {} more points", n - 2 * SHOWN));
            }
            if n <= 2 * SHOWN || i < SHOWN || i >= n - SHOWN {
                self.line(indent + 1, &format!("{} s -> {} {unit}", num(*tt), num(*v)));
            }
        }
    }
}

impl fmt::Display for Ir {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut o = Out { s: String::new() };
        o.header(self);
        o.datasheet(
            &self.datasheet,
            self.model.output.digital.as_ref().map(|d| d.quantity),
        );
        o.model(&self.model);
        for s in &self.scenes {
            o.scene(s);
        }
        f.write_str(&o.s)
    }
}

// One method per section of the printed form, in print order.
impl Out {
    fn header(&mut self, ir: &Ir) {
        let o = self;
        o.line(0, &format!("sagnac {}", ir.format_version));
        o.line(0, &format!("gyro {:?}", ir.gyro));
        if let Some(d) = &ir.description {
            o.line(0, &format!("description {d:?}"));
        }
        let files: Vec<String> = ir
            .files_read
            .iter()
            .map(|p| format!("{:?}", p.display().to_string()))
            .collect();
        o.line(0, &format!("files_read [{}]", files.join(", ")));
    }

    fn datasheet(&mut self, d: &Datasheet, self_digital: Option<crate::ir::DigitalQuantity>) {
        let o = self;
        o.line(0, "datasheet");
        o.q(1, "range", &d.range, "rad/s");
        let sf_unit = match self_digital {
            None => "V/(rad/s)",
            Some(crate::ir::DigitalQuantity::Rate) => "counts/(rad/s)",
            Some(crate::ir::DigitalQuantity::DeltaTheta) => "counts/rad",
        };
        o.q(1, "scale_factor", &d.scale_factor, sf_unit);
        o.oq(1, "bandwidth", &d.bandwidth, "Hz");
        o.oq(1, "arw", &d.arw, "rad/√s");
        o.oq(1, "bias_drift", &d.bias_drift, "rad/s");
        o.oq(1, "sf_stability", &d.sf_stability, "");
        match &d.operating_temperature {
            Some(r) => o.interval(1, "operating_temperature", r, "K"),
            None => o.line(1, "operating_temperature = none"),
        }
        // Keys added with format 1's datasheet vocabulary print only when given.
        if let Some(b) = &d.bias_instability {
            let key = match b.convention {
                BiasConvention::AllanMinimum => "bias_instability.allan_minimum",
                BiasConvention::Floor => "bias_instability.floor",
            };
            o.q(1, key, &b.stated, "rad/s");
            o.line(2, &format!("B = {} rad/s", num(b.b)));
        }
        for (key, q, unit) in [
            ("bias_repeatability", &d.bias_repeatability, "rad/s"),
            ("sf_nonlinearity", &d.sf_nonlinearity, ""),
            ("output_data_rate", &d.output_data_rate, "Hz"),
            ("g_sensitivity", &d.g_sensitivity, "rad/s/(m/s²)"),
        ] {
            if q.is_some() {
                o.oq(1, key, q, unit);
            }
        }
        for (key, w) in &d.notation {
            let parts: Vec<&str> = [w.plus_minus.then_some("±"), w.qualifier.map(|q| q.text())]
                .into_iter()
                .flatten()
                .collect();
            o.line(1, &format!("written {key}: {}", parts.join(" ")));
        }
    }

    fn model(&mut self, m: &Model) {
        let o = self;
        o.line(0, "model");
        o.line(1, "noise");
        let n = &m.noise;
        o.oq(2, "quantization", &n.quantization, "rad");
        o.oq(2, "arw", &n.arw, "rad/√s");
        match &n.bias_instability {
            Some(b) => {
                o.q(2, "bias_instability", &b.value, "rad/s");
                o.interval(3, "window", &b.window, "s");
                o.q(3, "sections_per_decade", &b.sections_per_decade, "");
            }
            None => o.line(2, "bias_instability = none"),
        }
        o.oq(2, "rrw", &n.rrw, "rad/s/√s");
        o.oq(2, "rate_ramp", &n.rate_ramp, "rad/s²");
        for (i, g) in n.gauss_markov.iter().enumerate() {
            o.line(2, &format!("gauss_markov[{i}]"));
            o.q(3, "sigma", &g.sigma, "rad/s");
            o.q(3, "correlation_time", &g.correlation_time, "s");
        }
        o.line(1, "turn_on");
        o.oq(2, "bias", &m.turn_on.bias, "rad/s");
        o.oq(2, "scale_factor", &m.turn_on.scale_factor, "");
        match &m.thermal {
            Some(t) => {
                o.line(1, "thermal");
                o.q(2, "warmup_time_constant", &t.warmup_time_constant, "s");
                o.q(2, "reference", &t.reference, "K");
                o.interval(2, "calibrated_range", &t.calibrated_range, "K");
                o.poly(
                    2,
                    "bias_t",
                    &t.bias_t,
                    &["rad/s", "rad/s/K", "rad/s/K²", "rad/s/K³"],
                );
                o.poly(2, "bias_tdot", &t.bias_tdot, &["rad/s", "rad/s/(K/s)"]);
                o.poly(2, "sf_t", &t.sf_t, &["", "1/K", "1/K²", "1/K³"]);
                o.poly(2, "sf_tdot", &t.sf_tdot, &["", "1/(K/s)"]);
            }
            None => o.line(1, "thermal = none"),
        }
        o.line(1, "output");
        o.line(2, &format!("saturation = {}", m.output.saturation));
        o.oq(2, "adc_resolution", &m.output.adc_resolution, "V");
        o.oq(2, "filter", &m.output.filter, "Hz");
        // Printed only when written, so analog specs print as before.
        if let Some(d) = &m.output.digital {
            let (what, unit) = match d.quantity {
                crate::ir::DigitalQuantity::Rate => ("rate", "rad/s"),
                crate::ir::DigitalQuantity::DeltaTheta => ("delta_theta", "rad"),
            };
            o.line(2, "digital");
            o.line(3, &format!("quantity = {what}"));
            o.q(3, "lsb", &d.lsb, unit);
            if let Some(b) = d.register_bits {
                o.line(3, &format!("register_bits = {b}"));
            }
            o.oq(3, "internal_rate", &d.internal_rate, "Hz");
            if let Some((f, _, _)) = &d.decimation {
                o.line(3, &format!("decimation = {f:?}"));
            }
        }
        // Printed only when present, so specs without a spread keep their snapshots.
        if let Some(sp) = &m.spread {
            o.line(1, "spread");
            o.oq(2, "quantization", &sp.quantization, "rad");
            o.oq(2, "arw", &sp.arw, "rad/√s");
            o.oq(2, "bias_instability", &sp.bias_instability, "rad/s");
            o.oq(2, "rrw", &sp.rrw, "rad/s/√s");
            o.oq(2, "rate_ramp", &sp.rate_ramp, "rad/s²");
            let polys: [(&str, &Option<Poly>, &[&str]); 4] = [
                (
                    "bias_t",
                    &sp.bias_t,
                    &["rad/s", "rad/s/K", "rad/s/K²", "rad/s/K³"],
                ),
                ("bias_tdot", &sp.bias_tdot, &["rad/s", "rad/s/(K/s)"]),
                ("sf_t", &sp.sf_t, &["", "1/K", "1/K²", "1/K³"]),
                ("sf_tdot", &sp.sf_tdot, &["", "1/(K/s)"]),
            ];
            for (key, p, units) in polys {
                match p {
                    Some(p) => o.poly(2, key, p, units),
                    None => o.line(2, &format!("{key} = none")),
                }
            }
        }
    }

    fn scene(&mut self, s: &Scene) {
        let o = self;
        o.line(0, &format!("scene {:?}", s.name));
        o.q(1, "sample_rate", &s.sample_rate, "Hz");
        o.q(1, "duration", &s.duration, "s");
        o.line(1, &format!("samples = {}", s.samples()));
        o.line(1, &format!("seed = {}", s.seed));
        // Printed only when written, so specs without budgets print as before.
        if let Some(b) = &s.budget {
            o.line(1, "budget");
            o.oq(2, "adev", &b.adev, "");
            o.oq(2, "bias", &b.bias, "rad/s");
        }
        match &s.rate {
            RateProfile::Static => o.line(1, "rate static"),
            RateProfile::Constant(q) => {
                o.line(1, "rate constant");
                o.q(2, "value", q, "rad/s");
            }
            RateProfile::Steps { dwell, rates } => {
                o.line(1, "rate steps");
                o.q(2, "dwell", dwell, "s");
                for (i, r) in rates.iter().enumerate() {
                    o.q(2, &format!("rates[{i}]"), r, "rad/s");
                }
            }
            RateProfile::Sinusoid { offset, components } => {
                o.line(1, "rate sinusoid");
                o.q(2, "offset", offset, "rad/s");
                for (i, c) in components.iter().enumerate() {
                    o.line(2, &format!("components[{i}]"));
                    o.q(3, "amplitude", &c.amplitude, "rad/s");
                    o.q(3, "frequency", &c.frequency, "Hz");
                    o.q(3, "phase", &c.phase, "rad");
                }
            }
            RateProfile::Table(t) => {
                o.line(1, "rate csv");
                o.table(2, t, "rad/s");
            }
        }
        match &s.ambient {
            AmbientProfile::Constant(q) => {
                o.line(1, "ambient constant");
                o.q(2, "value", q, "K");
            }
            AmbientProfile::Ramp {
                from,
                to,
                start,
                over,
            } => o.block(
                "ambient ramp",
                &[
                    ("from", from, "K"),
                    ("to", to, "K"),
                    ("start", start, "s"),
                    ("over", over, "s"),
                ],
            ),
            AmbientProfile::SoakCycle {
                low,
                high,
                soak,
                ramps,
            } => {
                let mut items = vec![("low", low, "K"), ("high", high, "K"), ("soak", soak, "s")];
                let names: Vec<String> = (0..ramps.len()).map(|i| format!("ramps[{i}]")).collect();
                items.extend(names.iter().zip(ramps).map(|(n, r)| (n.as_str(), r, "K/s")));
                o.block("ambient soak_cycle", &items);
            }
            AmbientProfile::Table(t) => {
                o.line(1, "ambient csv");
                o.table(2, t, "K");
            }
        }
    }
}
