//! The `.pvd` collection ParaView opens a dump's frames with, each at its simulated time.
//!
//! Written here, not with vtkio: vtkio reads and writes data sets but has no collection
//! format. A `.pvd` is one XML element per frame whose only text is our own file names and
//! numbers (no user text to escape). It is rewritten after every frame, so that a run that
//! stops still leaves a collection of every frame written.

use std::path::Path;

/// `target` as a path from the folder `base` (`../first/dump/particles_000000100.vtp`),
/// `/`-separated as ParaView reads it on every system (absolute without a shared root);
/// `None` if either cannot be resolved.
fn relative(target: &Path, base: &Path) -> Option<String> {
    let (target, base) = (target.canonicalize().ok()?, base.canonicalize().ok()?);
    let common = target.components().zip(base.components()).take_while(|(a, b)| a == b).count();
    if common == 0 {
        // No shared root (another drive): the absolute path.
        return Some(target.to_string_lossy().into_owned());
    }
    let up = base.components().count() - common;
    let down: Vec<String> = target.components().skip(common).map(|c| c.as_os_str().to_string_lossy().into_owned()).collect();
    Some(std::iter::repeat_n("..".to_owned(), up).chain(down).collect::<Vec<_>>().join("/"))
}

/// One data set of a frame: its part number and file name (relative to the `.pvd`).
pub struct Part<'a> {
    /// Part (block) number within the frame.
    pub part: usize,
    /// File name in the dump folder.
    pub file: &'a str,
}

/// The frames of a collection: (time, parts) in order.
#[derive(Debug, Default, Clone, serde::Serialize, serde::Deserialize)]
pub struct Collection {
    entries: Vec<(f64, usize, String)>,
}

impl Collection {
    /// Adds a frame's parts at `time` s.
    pub fn add(&mut self, time: f64, parts: &[Part]) {
        for p in parts {
            self.entries.push((time, p.part, p.file.to_owned()));
        }
    }

    /// A continued run's collection, for its dump folder `dir`: the frames before its
    /// checkpoint are listed where they are, in `dir` (it continues in the same folder) or
    /// else in `first`, the first part's dump folder, by a path relative to `dir`; frames
    /// found in neither are left out.
    pub fn relink(&mut self, dir: &Path, first: Option<&Path>) {
        self.entries.retain_mut(|(_, _, file)| {
            if dir.join(&*file).exists() {
                return true;
            }
            let Some(found) = first.map(|f| f.join(&*file)).filter(|f| f.exists()) else { return false };
            match relative(&found, dir) {
                Some(path) => {
                    *file = path;
                    true
                }
                None => false,
            }
        });
    }

    /// Whether some entry names `file`.
    pub fn names(&self, file: &str) -> bool {
        self.entries.iter().any(|e| e.2 == file)
    }

    /// Writes the collection to `path` (replacing it).
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let mut text = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
        for (time, part, file) in &self.entries {
            text.push_str(&format!("    <DataSet timestep=\"{time}\" part=\"{part}\" file=\"{file}\"/>\n"));
        }
        text.push_str("  </Collection>\n</VTKFile>\n");
        std::fs::write(path, text)
    }
}
