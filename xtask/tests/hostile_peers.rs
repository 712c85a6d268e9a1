//! Hostile probes of the casadi-peer table (issue 16 follow-up): the header line is checked
//! only by its first cell and its width, so a table whose columns are in another order, or
//! renamed, is read by position and its numbers land in the wrong fields.

use xtask::report::inputs::casadi_peer::parse_casadi_peer;

const HEADER: &str =
    "implementation\tmodel\tns_per_call\tarithmetic\tinstructions\ttrig\tsqrt\tmax_rel_error\n";

/// A complete table under `header`; the rows are written in the order of [`HEADER`].
fn table(header: &str) -> String {
    format!(
        "{header}casadi\tcomplete\t100\t500\t600\t18\t3\t1e-15\n\
         casadi\tsimplified\t90\t400\t500\t18\t3\t1e-15\n\
         rust\tcomplete\t50\t300\t-\t9\t3\t1e-16\n\
         rust\tsimplified\t40\t200\t-\t9\t3\t0\n"
    )
}

#[test]
fn the_table_of_the_documented_header_is_read() {
    let peer = parse_casadi_peer(&table(HEADER)).expect("a valid table");
    let row = peer.get("casadi", "complete").expect("row");
    assert_eq!((row.ns, row.arithmetic), (100.0, 500));
}

/// A header with `ns` and `arithmetic` swapped describes rows whose time is 500 ns and
/// whose count is 100; the parser took them by position and reported 100 ns and 500
/// operations. Now refused, naming line 1 and the column.
#[test]
fn a_header_with_other_columns_is_refused() {
    let swapped = HEADER.replace("ns_per_call\tarithmetic", "arithmetic\tns_per_call");
    let renamed = HEADER.replace("max_rel_error", "speed_up");
    for header in [swapped, renamed] {
        match parse_casadi_peer(&table(&header)) {
            Ok(peer) => panic!(
                "header {header:?} accepted, casadi complete read as {:?}",
                peer.get("casadi", "complete")
            ),
            Err(e) => assert_eq!(e.line, 1, "{e}"),
        }
    }
}
