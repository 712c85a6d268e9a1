//! `agile-wrist workspace`, run as a user would: the CSV holds the whole grid, the Agile
//! Wrist is isotropic at home (inverse condition number 1, docs/model.md section 4),
//! unreachable points are marked, bad options are refused.

use std::fs;
use std::path::Path;

use agile_wrist_cli::workspace::CSV_HEADER;

mod support;

use support::{agile_wrist, text, workspace_root};

fn utf8(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// Runs `workspace --out DIR extra`, expects success, returns the CSV rows as fields.
fn run(dir: &Path, extra: &[&str]) -> Vec<Vec<String>> {
    let out = dir.join("out");
    let mut args = vec!["workspace", "--out", utf8(&out)];
    args.extend_from_slice(extra);
    let output = agile_wrist(&args);
    assert!(
        output.status.success(),
        "{args:?}\n{}\n{}",
        text(&output.stdout),
        text(&output.stderr)
    );
    let content = fs::read_to_string(out.join("workspace.csv")).expect("read csv");
    let mut lines = content.lines();
    assert_eq!(lines.next(), Some(CSV_HEADER));
    assert_eq!(
        CSV_HEADER,
        "azimuth_deg,tilt_deg,torsion_deg,reachable,inv_cond,det_k"
    );
    lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

fn number(field: &str) -> f64 {
    field
        .parse()
        .unwrap_or_else(|_| panic!("`{field}` is not a number"))
}

#[test]
fn the_csv_holds_the_grid_and_the_agile_wrist_is_isotropic_at_home() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let rows = run(dir.path(), &["--resolution", "4", "--torsion", "0,45"]);
    // 2 torsions x 16 azimuths x 5 tilts.
    assert_eq!(rows.len(), 2 * 16 * 5);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), 6, "{row:?}");
        let (torsion, tilt, azimuth) = (k / 80, (k % 80) / 16, k % 16);
        assert_eq!(number(&row[0]), 22.5 * azimuth as f64, "{row:?}");
        assert_eq!(number(&row[1]), 22.5 * tilt as f64, "{row:?}");
        assert_eq!(number(&row[2]), 45.0 * torsion as f64, "{row:?}");
        assert!(row[3] == "1" || row[3] == "0", "{row:?}");
        if row[3] == "1" && !row[5].is_empty() {
            let inv_cond = number(&row[4]);
            assert!((0.0..=1.0 + 1e-12).contains(&inv_cond), "{row:?}");
        }
    }
    // Home: tilt 0 at torsion 0, whatever the azimuth.
    for row in &rows[..16] {
        let inv_cond = number(&row[4]);
        assert!((inv_cond - 1.0).abs() < 1e-12, "{row:?}");
        assert!(
            (number(&row[5]).abs() - 1.0).abs() < 1e-12,
            "|det K| = 1: {row:?}"
        );
    }
    // Away from home the wrist is not isotropic.
    assert!(rows[16..80].iter().all(|r| number(&r[4]) < 0.999), "tilted");
    for name in ["workspace_torsion_0.svg", "workspace_torsion_45.svg"] {
        let svg = fs::read_to_string(dir.path().join("out").join(name)).expect("svg");
        for text in [
            "Agile Wrist",
            "inv. cond. of K",
            "unreachable",
            "singular",
            "θ 90°",
        ] {
            assert!(svg.contains(text), "{name} lacks {text:?}");
        }
    }
}

#[test]
fn unreachable_points_are_marked_with_empty_fields() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let robot = workspace_root().join("robots/non-orthogonal.toml");
    let rows = run(
        dir.path(),
        &[
            "--robot",
            utf8(&robot),
            "--resolution",
            "6",
            "--max-tilt",
            "180",
        ],
    );
    let unreachable: Vec<&Vec<String>> = rows.iter().filter(|r| r[3] == "0").collect();
    assert!(
        !unreachable.is_empty(),
        "the platform upside down is out of reach"
    );
    for row in &unreachable {
        assert_eq!((row[4].as_str(), row[5].as_str()), ("", ""), "{row:?}");
    }
    // Tilted by 120 degrees towards -y0 (a turn of 120 degrees about x0) is out of reach, as
    // `simulate --initial` finds; home is reachable.
    let tilted = rows
        .iter()
        .find(|r| r[0] == "270" && r[1] == "120")
        .expect("grid point");
    assert_eq!(tilted[3], "0", "{tilted:?}");
    assert!(rows.iter().filter(|r| r[1] == "0").all(|r| r[3] == "1"));
}

/// Expects `workspace args` to fail with `code`, no panic, and no output folder.
fn refused(extra: &[&str], code: i32) -> String {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().join("out");
    let mut args = vec!["workspace", "--out", utf8(&out)];
    args.extend_from_slice(extra);
    let output = agile_wrist(&args);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(code), "{args:?}\n{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.exists(), "nothing written for {args:?}");
    stderr
}

#[test]
fn bad_options_are_refused() {
    assert!(refused(&["--resolution", "1"], 2).contains("from 2 to 360"));
    refused(&["--resolution", "ten"], 2);
    assert!(refused(&["--max-tilt", "0"], 2).contains("above 0"));
    refused(&["--max-tilt", "200"], 2);
    assert!(refused(&["--torsion", "0,x"], 2).contains("`x`"));
    refused(&["--torsion", "400"], 2);
    assert!(refused(&["--torsion", "10,10", "--resolution", "2"], 1).contains("twice"));
    // One map and one open file per torsion: at most 100.
    let many: Vec<String> = (0..101).map(|k| k.to_string()).collect();
    let stderr = refused(&["--torsion", &many.join(","), "--resolution", "2"], 1);
    assert!(
        stderr.contains("101 torsions are too many: at most 100"),
        "{stderr}"
    );
}

/// Above resolution 90 the map pools neighbouring points into one drawn cell: the SVG holds
/// one polygon per cell, while the CSV keeps every point.
#[test]
fn maps_of_fine_grids_are_drawn_with_pooled_cells() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let rows = run(dir.path(), &["--resolution", "92"]);
    let svg = fs::read_to_string(dir.path().join("out/workspace_torsion_0.svg")).expect("svg");
    assert_eq!(rows.len(), 4 * 92 * 93);
    // 2 x 2 points per cell: 184 azimuth cells x 47 tilt cells.
    assert_eq!(svg.matches("<polygon").count(), 184 * 47);
}

#[test]
fn an_output_path_that_is_a_file_is_refused() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let file = dir.path().join("plain");
    fs::write(&file, "x").expect("write");
    let output = agile_wrist(&["workspace", "--out", utf8(&file), "--resolution", "2"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(text(&output.stderr).contains("not a folder"));
}
