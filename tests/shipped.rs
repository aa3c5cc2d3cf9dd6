//! Every shipped scenario and sweep file resolves as it stands (the format moves; a file
//! that no longer loads would only be found by the user who runs it).

use std::path::{Path, PathBuf};

fn ron_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(ron_files(&path));
        } else if path.extension().is_some_and(|e| e == "ron") {
            out.push(path);
        }
    }
    out.sort();
    out
}

#[test]
fn every_shipped_scenario_resolves() {
    let files = ron_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios"));
    assert!(files.len() >= 10, "{files:?}");
    for f in &files {
        // A scene that starts from a settled state resolves once its settling run wrote the
        // checkpoint (its header says which run): here, everything but that state.
        let (scenario, _) = flexdem::scenario::load_file(f).unwrap_or_else(|e| panic!("{e}"));
        if let Some(from) = &scenario.start_from {
            let checkpoint = f.parent().unwrap().join(from);
            let text = std::fs::read_to_string(f).unwrap();
            let settling = text.lines().find(|l| l.contains("flexdem run") && l.contains("_settle.ron") || l.contains("Run first"));
            assert!(settling.is_some(), "{}: the header names the run that writes {from}", f.display());
            // `runs/<settle scene>/checkpoints/step_<N>.checkpoint`: that shipped scene's last step is N.
            let path = Path::new(from);
            let settle_name = path.parent().and_then(Path::parent).and_then(Path::file_name).unwrap().to_str().unwrap();
            let step: u64 = path.file_stem().unwrap().to_str().unwrap().strip_prefix("step_").unwrap().parse().unwrap();
            let settle = files.iter().find(|g| flexdem::scenario::load_file(g).is_ok_and(|(s, _)| s.name == settle_name));
            let settle = settle.unwrap_or_else(|| panic!("{}: no shipped scenario is named {settle_name}", f.display()));
            assert_eq!(flexdem::Scene::load(settle).unwrap().step_count(), step, "{}: {} ends at another step", f.display(), settle.display());
            if !checkpoint.exists() {
                flexdem::Scene::load_edited(f, |s| s.start_from = None).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
                continue;
            }
        }
        flexdem::Scene::load(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    }
}

#[test]
fn every_shipped_sweep_resolves() {
    let files = ron_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps"));
    assert!(files.len() >= 10, "{files:?}");
    for f in &files {
        flexdem::sweep::Sweep::load(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    }
}

#[path = "common/xiao2019_quick.rs"]
mod xiao2019_quick;

/// The shipped quick variants are the full study scenes with the quick source: they follow
/// every change of the full scenes' geometry and materials. `FLEXDEM_BLESS=1` rewrites them.
#[test]
fn the_quick_study_variants_are_the_full_scenes_with_the_quick_source() {
    for file in ["xiao2019_rigid.ron", "xiao2019_flexible.ron"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(xiao2019_quick::quick_file(file));
        let made = xiao2019_quick::quick_text(file);
        if std::env::var("FLEXDEM_BLESS").is_ok() {
            std::fs::write(&path, &made).unwrap();
        }
        let shipped = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(shipped == made, "{} is not {file} with the quick source: run FLEXDEM_BLESS=1 cargo test --release --test shipped", path.display());
    }
}
