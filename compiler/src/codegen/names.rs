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
    if syn::parse_str::<syn::Ident>(&out).is_err() {
        out.push('_');
    }
    out
}

/// A user-given module name must be an identifier (not a keyword).
pub fn check_ident(name: &str) -> Result<String, String> {
    match syn::parse_str::<syn::Ident>(name) {
        Ok(_) => Ok(name.to_owned()),
        Err(_) => Err(format!(
            "module name `{name}` is not a Rust identifier (or is a keyword)"
        )),
    }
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
}
