//! Module names: the gyro name in snake case, checked to be a Rust identifier.

/// Snake case of a gyro name: `VG910Q` → `vg910q`, `MyGyro-2` → `my_gyro_2`, `ARW-only` →
/// `arw_only`. A leading digit gets a `gyro_` prefix, a keyword a trailing `_`.
pub fn module_name_for(gyro: &str) -> String {
    let mut out = String::new();
    let mut prev: Option<char> = None;
    for c in gyro.chars() {
        if c.is_ascii_alphanumeric() {
            if c.is_ascii_uppercase() && prev.is_some_and(|p| p.is_ascii_lowercase()) {
                out.push('_');
            }
            out.push(c.to_ascii_lowercase());
        } else if !out.is_empty() && !out.ends_with('_') {
            out.push('_');
        }
        prev = Some(c);
    }
    while out.ends_with('_') {
        out.pop();
    }
    if out.is_empty() {
        out.push_str("gyro");
    }
    if out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert_str(0, "gyro_");
    }
    if check_ident(&out).is_err() {
        out.push('_');
    }
    out
}

/// A user-given module name (also the package name of a `sagnac gen` crate): an ASCII Rust
/// identifier that cargo accepts as a package name — `[A-Za-z_][A-Za-z0-9_]*`, not `_`, not a
/// keyword, not a raw identifier (`r#type`), not a name cargo or the generated code reserves.
pub fn check_ident(name: &str) -> Result<String, String> {
    let shown = name.escape_debug();
    let ascii = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !ascii || name == "_" {
        return Err(format!(
            "module name `{shown}` is not an ASCII Rust identifier (letters, digits and `_`, \
             not starting with a digit)"
        ));
    }
    if syn::parse_str::<syn::Ident>(name).is_err() {
        return Err(format!(
            "module name `{shown}` is not a Rust identifier (it is a keyword)"
        ));
    }
    // Cargo refuses `test` and the built-in crates' names; the generated crate itself depends
    // on the runtime.
    const RESERVED: [&str; 6] = [
        "test",
        "std",
        "core",
        "alloc",
        "proc_macro",
        "sagnac_runtime",
    ];
    if RESERVED.contains(&name) {
        return Err(format!(
            "module name `{shown}` is reserved (cargo or the generated crate uses it)"
        ));
    }
    Ok(name.to_owned())
}

/// `s` on one line for a `//` or `#` comment: control characters (newlines) escaped, so a
/// path or label cannot end the comment and start code.
pub fn comment_safe(s: &str) -> String {
    s.chars()
        .flat_map(|c| {
            if c.is_control() {
                c.escape_default().collect::<Vec<_>>()
            } else {
                vec![c]
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snake_case_names() {
        assert_eq!(module_name_for("VG910Q"), "vg910q");
        assert_eq!(module_name_for("ARW-only"), "arw_only");
        assert_eq!(module_name_for("FOG-full"), "fog_full");
        assert_eq!(module_name_for("MyGyro-2"), "my_gyro_2");
        assert_eq!(module_name_for("9axis"), "gyro_9axis");
        assert_eq!(module_name_for("Type"), "type_");
        assert_eq!(module_name_for("--"), "gyro");
        assert_eq!(module_name_for("Ünïcode gyro"), "n_code_gyro");
        assert!(check_ident("fn").is_err());
        assert!(check_ident("vg_1").is_ok());
    }

    #[test]
    fn module_names_cargo_rejects_are_refused() {
        for bad in [
            "ünï", "r#type", "type", "_", "9a", "a-b", "a\nb", "", "test", "core",
        ] {
            assert!(check_ident(bad).is_err(), "{bad:?} accepted");
        }
        assert_eq!(comment_safe("a\nbuild = 1"), "a\\nbuild = 1");
    }
}
