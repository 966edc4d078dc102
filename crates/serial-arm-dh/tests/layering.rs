//! General below, paper above: no module outside `src/korayem/` names the Korayem module tree
//! in code (doc comments may point to it), and no source file grows past the size a reader can
//! hold.

use std::path::{Path, PathBuf};

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

fn all_sources() -> Vec<PathBuf> {
    let mut files = Vec::new();
    sources(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut files);
    files.sort();
    files
}

#[test]
fn general_modules_never_import_the_paper_model() {
    let korayem = Path::new(env!("CARGO_MANIFEST_DIR")).join("src").join("korayem");
    let mut offenders = Vec::new();
    for file in all_sources().into_iter().filter(|f| !f.starts_with(&korayem)) {
        let text = std::fs::read_to_string(&file).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.trim_start();
            if code.starts_with("//") {
                continue;
            }
            let is_lib_rs = file.ends_with("src/lib.rs");
            // lib.rs declares the module (`pub mod korayem;`); nothing else may name it.
            if code.contains("korayem") && !(is_lib_rs && code == "pub mod korayem;") {
                offenders.push(format!("{}:{}: {}", file.display(), n + 1, code));
            }
        }
    }
    assert!(offenders.is_empty(), "general modules naming the Korayem tree:\n{}", offenders.join("\n"));
}

#[test]
fn source_files_stay_readable() {
    for file in all_sources() {
        let lines = std::fs::read_to_string(&file).unwrap().lines().count();
        assert!(lines <= 520, "{} has {lines} lines (at most about 500)", file.display());
    }
}
