//! The operation counts that `entry_points` reports (and `agile-wrist ops`, BENCHMARKS.md
//! print) are the operations of the emitted code: counted here from the Rust source by its
//! syntax tree, which shares nothing with the generator's own counting over the graph.

use agile_wrist_codegen::{entry_points, generate, OpCounts, Options, RobotParams};

/// Counts the operators and calls of one expression of generated code.
fn count_expr(e: &syn::Expr, c: &mut OpCounts) {
    use syn::{BinOp, Expr, UnOp};
    match e {
        Expr::Binary(b) => {
            match b.op {
                BinOp::Add(_) | BinOp::Sub(_) => c.add_sub += 1,
                BinOp::Mul(_) => c.mul += 1,
                BinOp::Div(_) => c.div += 1,
                _ => {}
            }
            count_expr(&b.left, c);
            count_expr(&b.right, c);
        }
        // A negative constant is written `-1.5f64`: a literal, not an operation.
        Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => {
            if !matches!(&*u.expr, Expr::Lit(_)) {
                c.neg += 1;
            }
            count_expr(&u.expr, c);
        }
        Expr::Unary(u) => count_expr(&u.expr, c),
        Expr::Paren(p) => count_expr(&p.expr, c),
        Expr::Call(call) => {
            if let Expr::Path(p) = &*call.func {
                match p
                    .path
                    .segments
                    .last()
                    .map(|s| s.ident.to_string())
                    .as_deref()
                {
                    Some("sqrt") => c.sqrt += 1,
                    Some("atan2") => c.atan2 += 1,
                    _ => {}
                }
            }
            call.args.iter().for_each(|a| count_expr(a, c));
        }
        Expr::Struct(s) => s.fields.iter().for_each(|f| count_expr(&f.expr, c)),
        Expr::Array(a) => a.elems.iter().for_each(|x| count_expr(x, c)),
        Expr::Index(i) => count_expr(&i.expr, c),
        _ => {}
    }
}

/// The counts of every public function of `source` (the scalar entry points), in order.
fn counts_in_source(source: &str) -> Vec<(String, OpCounts)> {
    let file = syn::parse_file(source).expect("generated code parses");
    file.items
        .iter()
        .filter_map(|item| match item {
            syn::Item::Fn(f)
                if matches!(f.vis, syn::Visibility::Public(_)) && f.sig.ident != "atan2" =>
            {
                let mut c = OpCounts::default();
                for stmt in &f.block.stmts {
                    match stmt {
                        syn::Stmt::Local(syn::Local {
                            init: Some(init), ..
                        }) => count_expr(&init.expr, &mut c),
                        syn::Stmt::Expr(e, _) => count_expr(e, &mut c),
                        _ => {}
                    }
                }
                Some((f.sig.ident.to_string(), c))
            }
            _ => None,
        })
        .collect()
}

#[test]
fn reported_counts_are_the_operations_of_the_emitted_code() {
    for params in [
        RobotParams::agile_wrist(),
        RobotParams::non_orthogonal_wrist(),
    ] {
        let source = generate(&params, &Options::default()).expect("valid robot");
        let counted = counts_in_source(&source);
        let reported: Vec<(String, OpCounts)> = entry_points(&params)
            .expect("valid robot")
            .into_iter()
            .map(|e| (e.name, e.ops))
            .collect();
        assert_eq!(
            counted.iter().map(|(n, _)| n).collect::<Vec<_>>(),
            reported.iter().map(|(n, _)| n).collect::<Vec<_>>(),
            "entry points of {}",
            params.name
        );
        for ((name, counted), (_, reported)) in counted.iter().zip(&reported) {
            assert_eq!(
                counted, reported,
                "{} {name}: source vs reported",
                params.name
            );
            assert!(counted.arithmetic() > 0, "{} {name}", params.name);
        }
    }
}
