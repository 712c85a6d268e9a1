//! Every public function of the runtime library (`agile-wrist`, `runtime/src`) carries a
//! doctest: an example in its documentation that `cargo test --doc` compiles and runs.

use std::path::{Path, PathBuf};

fn runtime_sources() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .expect("runtime/src is readable")
            .map(|e| e.expect("directory entry").path())
            .collect();
        entries.sort();
        for path in entries {
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    let mut out = Vec::new();
    walk(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../runtime/src"),
        &mut out,
    );
    out
}

/// The documentation lines of an item.
fn doc_text(attrs: &[syn::Attribute]) -> String {
    attrs
        .iter()
        .filter(|a| a.path().is_ident("doc"))
        .filter_map(|a| match &a.meta {
            syn::Meta::NameValue(nv) => match &nv.value {
                syn::Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Str(s),
                    ..
                }) => Some(s.value()),
                _ => None,
            },
            _ => None,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn is_public(vis: &syn::Visibility) -> bool {
    matches!(vis, syn::Visibility::Public(_))
}

/// `(file, name)` of every public function or method (in an inherent impl) without an example.
fn undocumented(file: &Path, items: &[syn::Item], out: &mut Vec<String>) {
    let missing = |attrs: &[syn::Attribute]| !doc_text(attrs).contains("```");
    for item in items {
        match item {
            syn::Item::Fn(f) if is_public(&f.vis) && missing(&f.attrs) => {
                out.push(format!("{}: fn {}", file.display(), f.sig.ident));
            }
            syn::Item::Impl(imp) if imp.trait_.is_none() => {
                for it in &imp.items {
                    if let syn::ImplItem::Fn(f) = it {
                        if is_public(&f.vis) && missing(&f.attrs) {
                            out.push(format!("{}: method {}", file.display(), f.sig.ident));
                        }
                    }
                }
            }
            syn::Item::Mod(m) if is_public(&m.vis) => {
                if let Some((_, inner)) = &m.content {
                    undocumented(file, inner, out);
                }
            }
            _ => {}
        }
    }
}

#[test]
fn every_public_function_of_the_runtime_has_a_doctest() {
    let mut missing = Vec::new();
    let sources = runtime_sources();
    assert!(sources.len() > 5, "found only {sources:?}");
    for path in sources {
        let text = std::fs::read_to_string(&path).expect("source is readable");
        let file = syn::parse_file(&text).expect("source parses");
        undocumented(&path, &file.items, &mut missing);
    }
    assert!(
        missing.is_empty(),
        "{} public functions without an example in their docs:\n{}",
        missing.len(),
        missing.join("\n")
    );
}
