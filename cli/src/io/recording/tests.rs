use super::*;

fn csv_file(text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("r.csv");
    std::fs::write(&p, text).unwrap();
    (dir, p)
}

#[test]
fn header_comments_and_line_numbers() {
    let (_d, p) = csv_file("# a comment\nt_s, rate\n\n0, 1.5\n  # indented\n0.5,2\n");
    let t = read_table(&p).unwrap();
    assert!(t.named);
    assert_eq!(t.names, ["t_s", "rate"]);
    assert_eq!(t.columns, [vec![0.0, 0.5], vec![1.5, 2.0]]);
    assert_eq!(t.lines, [4, 6]);
    assert_eq!(t.time_column(), Some(0));
    assert_eq!(t.find(&ColumnSel::Name("rate".into())).unwrap(), 1);
    let e = t.find(&ColumnSel::Index(5)).unwrap_err();
    assert_eq!(e.message().unwrap(), "no column 5 (columns: t_s, rate)");
}

#[test]
fn errors_name_the_line() {
    let (_d, p) = csv_file("1\n2\n\nx\n");
    let e = read_table(&p).unwrap_err();
    assert_eq!(
        e.message().unwrap(),
        format!("{}:4: `x` is not a number", p.display())
    );
    let (_d, p) = csv_file("1,2\n3\n");
    let e = read_table(&p).unwrap_err();
    assert_eq!(
        e.message().unwrap(),
        format!("{}:2: 1 fields, expected 2", p.display())
    );
    let (_d, p) = csv_file("1\n\u{0}\n");
    assert_eq!(read_table(&p).unwrap_err().exit_code(), 1);
    let (_d, p) = csv_file("# nothing\n");
    assert!(
        read_table(&p)
            .unwrap_err()
            .message()
            .unwrap()
            .ends_with(": no data")
    );
}

#[test]
fn not_utf8() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("r.csv");
    std::fs::write(&p, b"1\n\xff\xfe\n").unwrap();
    let e = read_table(&p).unwrap_err();
    assert_eq!(
        e.message().unwrap(),
        format!("{}:2: not UTF-8 text", p.display())
    );
}

#[test]
fn theta_from_a_bare_column() {
    let (_d, p) = csv_file("1\n2\n3\n4\n");
    let opts = ReadOptions {
        column: None,
        rate: Some(10.0),
        scale: 2.0,
        gaps: Gaps::Refuse,
    };
    let l = load_theta(&p, &opts).unwrap();
    assert_eq!((l.samples, l.dt, l.column.as_str()), (4, 0.1, "0"));
    let no_rate = ReadOptions { rate: None, ..opts };
    let e = load_theta(&p, &no_rate).err().unwrap();
    assert!(
        e.message()
            .unwrap()
            .ends_with("give the sample rate with --rate HZ")
    );
}
