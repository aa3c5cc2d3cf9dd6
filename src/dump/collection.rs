//! The `.pvd` collection ParaView opens a dump's frames with, each at its simulated time.
//!
//! Written here, not with vtkio: vtkio reads and writes data sets but has no collection
//! format. A `.pvd` is one XML element per frame whose only text is our own file names and
//! numbers (no user text to escape). It is rewritten after every frame, so that a run that
//! stops still leaves a collection of every frame written.

use std::path::Path;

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

    /// Keeps the entries whose file is in `dir` (a continued run lists the frames before
    /// its checkpoint only where they are, i.e. when it continues in the same folder).
    pub fn keep_present(&mut self, dir: &Path) {
        self.entries.retain(|(_, _, file)| dir.join(file).exists());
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
