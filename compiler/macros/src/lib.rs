//! The proc macro behind `sagnac::gyro!`. Thin: parse the arguments, call the compiler library,
//! turn diagnostics into one `compile_error!` plus a stub module.
//!
//! Not meant to be called directly: the facade's `gyro!` passes its `$crate` first so that the
//! generated code reaches the runtime even when the user renames the dependency.

use std::path::PathBuf;

use proc_macro2::{TokenStream, TokenTree};
use quote::{format_ident, quote};
use sagnac_compiler::codegen::{self, Float};
use syn::parse::{Parse, ParseStream};
use syn::{Ident, LitStr, Token};

#[doc(hidden)]
#[proc_macro]
pub fn gyro_impl(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    let input = TokenStream::from(input);
    let (krate, rest) = split_krate(input);
    let (simulator, rest) = split_sim_flag(rest);
    match syn::parse2::<Args>(rest) {
        Ok(args) => expand(krate, simulator, args).into(),
        Err(e) => e.to_compile_error().into(),
    }
}

/// `$crate` arrives as the tokens before the first top-level comma.
fn split_krate(input: TokenStream) -> (TokenStream, TokenStream) {
    let mut krate = TokenStream::new();
    let mut iter = input.into_iter();
    for tt in iter.by_ref() {
        if let TokenTree::Punct(p) = &tt
            && p.as_char() == ','
        {
            break;
        }
        krate.extend([tt]);
    }
    (krate, iter.collect())
}

/// The facade passes `sim = true|false` (its `sim` feature) after `$crate`: without it only the
/// `no_std` compensator is emitted.
fn split_sim_flag(input: TokenStream) -> (bool, TokenStream) {
    let tokens: Vec<TokenTree> = input.clone().into_iter().collect();
    if let [
        TokenTree::Ident(key),
        TokenTree::Punct(eq),
        TokenTree::Ident(val),
        TokenTree::Punct(comma),
        rest @ ..,
    ] = tokens.as_slice()
        && key == "sim"
        && eq.as_char() == '='
        && comma.as_char() == ','
    {
        return (val == "true", rest.iter().cloned().collect());
    }
    (true, input)
}

struct Args {
    path: LitStr,
    scene: Option<LitStr>,
    name: Option<Ident>,
    float: Float,
    plan: bool,
}

impl Parse for Args {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let path: LitStr = input.parse()?;
        let mut args = Args {
            path,
            scene: None,
            name: None,
            float: Float::F64,
            plan: false,
        };
        while !input.is_empty() {
            input.parse::<Token![,]>()?;
            if input.is_empty() {
                break;
            }
            let key: Ident = input.parse()?;
            input.parse::<Token![=]>()?;
            match key.to_string().as_str() {
                "scene" => args.scene = Some(input.parse()?),
                "name" => args.name = Some(input.parse()?),
                "plan" => args.plan = input.parse::<syn::LitBool>()?.value,
                "float" => {
                    let ty: Ident = input.parse()?;
                    args.float = match ty.to_string().as_str() {
                        "f64" => Float::F64,
                        "f32" => Float::F32,
                        _ => return Err(syn::Error::new(ty.span(), "expected `f64` or `f32`")),
                    };
                }
                other => {
                    return Err(syn::Error::new(
                        key.span(),
                        format!(
                            "unknown argument `{other}`; expected `scene = \"...\"`, `name = ident`, `float = f32|f64` or `plan = true`"
                        ),
                    ));
                }
            }
        }
        Ok(args)
    }
}

/// The folder `gyro!` may read in: the crate's own, or the workspace's when the crate is a
/// member (the nearest ancestor whose Cargo.toml has a `[workspace]` table), so a member can
/// use the workspace's shared specs but nothing outside the user's project.
fn readable_root(manifest_dir: &std::path::Path) -> PathBuf {
    manifest_dir
        .ancestors()
        .find(|d| {
            std::fs::read_to_string(d.join("Cargo.toml"))
                .is_ok_and(|t| t.lines().any(|l| l.trim() == "[workspace]"))
        })
        .unwrap_or(manifest_dir)
        .to_path_buf()
}

fn expand(krate: TokenStream, simulator: bool, args: Args) -> TokenStream {
    let span = args.path.span();
    let rel = args.path.value();
    let root = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_default();
    let path = root.join(&rel);
    let stub_name = args
        .name
        .clone()
        .unwrap_or_else(|| format_ident!("{}", stub_module_name(&rel), span = span));

    let opts = codegen::Options {
        runtime: quote!(#krate::__private::runtime),
        module_name: args.name.as_ref().map(|n| n.to_string()),
        scene: args.scene.as_ref().map(LitStr::value),
        float: args.float,
        spec_label: rel.clone(),
        simulator,
        plan: args.plan,
    };
    // The macro reads only inside the crate's folder (its workspace's, for a workspace member):
    // the spec and every CSV it names.
    let scope = sagnac_compiler::files::Scope::Within(readable_root(&root));
    if let Err(why) = scope.admits(&root, &path) {
        let msg = format!(
            "refusing to read the spec `{rel}`: {why} (the crate's folder or its workspace)"
        );
        let err = syn::Error::new(span, msg).to_compile_error();
        let stub = codegen::stub_module(&stub_name.to_string(), &opts);
        return quote! {
            #err
            #stub
        };
    }
    let result = sagnac_compiler::compile_file_scoped(&path, &rel, &scope)
        .and_then(|checked| codegen::generate(&checked, &opts).map(|g| (checked, g)));
    match result {
        Ok((checked, generated)) => {
            let tokens = generated.tokens;
            let includes = checked.ir.files_read.iter().filter_map(|f| {
                let abs = f.canonicalize().ok()?;
                let abs = abs.to_str()?.to_owned();
                Some(quote!(
                    const _: &str = include_str!(#abs);
                ))
            });
            // include_str! makes cargo rebuild the user's crate when a spec or CSV changes.
            quote! {
                #tokens
                const _: () = { #(#includes)* };
            }
        }
        Err(diags) => {
            // rustc prefixes `error: ` itself.
            let rendered = diags.render_plain();
            let msg = rendered.strip_prefix("error: ").unwrap_or(&rendered);
            let err = syn::Error::new(span, msg).to_compile_error();
            // A stub module so that one bad spec gives one error, not one per use of the module.
            let stub = codegen::stub_module(&stub_name.to_string(), &opts);
            quote! {
                #err
                #stub
            }
        }
    }
}

/// Module name used for the stub when the spec cannot be read: its file stem in snake case.
fn stub_module_name(rel: &str) -> String {
    let stem = std::path::Path::new(rel)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("gyro");
    let mut out: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    out
}
