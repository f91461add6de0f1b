//! The one rule every writer follows: nothing Boresight writes may replace a file it
//! read. The CLI, `batch` and the workbench ask an [`InputGuard`] before each export,
//! report, session, profile or converted file.
//!
//! Paths are compared as the file system resolves them, so `./a/../fcr.csv`, a
//! symbolic link to `fcr.csv` and (on Unix) a hard link to it all count as `fcr.csv`.

use std::path::{Component, Path, PathBuf};

/// The files of one trial (recordings, sensors, attitude, profiles, renames, the
/// session file) that no output may replace.
#[derive(Debug, Clone, Default)]
pub struct InputGuard {
    inputs: Vec<GuardedFile>,
}

#[derive(Debug, Clone)]
struct GuardedFile {
    /// As the user named it, for the message.
    shown: PathBuf,
    resolved: PathBuf,
    identity: Option<FileIdentity>,
}

/// A target that names one of the inputs.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{} would write over the input {}; choose another path", target.display(), input.display())]
pub struct WouldOverwrite {
    pub target: PathBuf,
    pub input: PathBuf,
}

impl InputGuard {
    /// A guard over these inputs.
    pub fn of<P: AsRef<Path>>(inputs: impl IntoIterator<Item = P>) -> Self {
        let mut guard = InputGuard::default();
        for input in inputs {
            guard.add(input.as_ref());
        }
        guard
    }

    /// Guards one more file (read already, or about to be read).
    pub fn add(&mut self, input: &Path) {
        if is_stdout(input) {
            return;
        }
        self.inputs.push(GuardedFile {
            shown: input.to_path_buf(),
            resolved: resolve(input),
            identity: FileIdentity::of(input),
        });
    }

    /// The inputs guarded, as they were named.
    pub fn inputs(&self) -> impl Iterator<Item = &Path> {
        self.inputs.iter().map(|f| f.shown.as_path())
    }

    /// Whether `target` may be written: `Err` names the input it would replace.
    /// Standard output (`-`) and devices (`/dev/null`) are always allowed.
    ///
    /// # Errors
    /// `target` resolves to one of the guarded inputs.
    pub fn check(&self, target: &Path) -> Result<(), WouldOverwrite> {
        if is_stdout(target) || std::fs::metadata(target).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
            return Ok(());
        }
        let resolved = resolve(target);
        let identity = FileIdentity::of(target);
        let clash = self
            .inputs
            .iter()
            .find(|input| input.resolved == resolved || (identity.is_some() && input.identity == identity));
        match clash {
            Some(input) => Err(WouldOverwrite {
                target: target.to_path_buf(),
                input: input.shown.clone(),
            }),
            None => Ok(()),
        }
    }
}

impl InputGuard {
    /// The first input inside `folder` (which a writer is about to empty), as named.
    #[must_use]
    pub fn first_inside(&self, folder: &Path) -> Option<&Path> {
        let folder = resolve(folder);
        self.inputs
            .iter()
            .find(|input| input.resolved.starts_with(&folder))
            .map(|input| input.shown.as_path())
    }
}

/// Two outputs of one run that name the same file (the second would replace the
/// first): the first such pair, as named.
#[must_use]
pub fn same_output_twice<'a>(outputs: &[&'a Path]) -> Option<(&'a Path, &'a Path)> {
    let resolved: Vec<(PathBuf, &Path)> = outputs
        .iter()
        .filter(|p| !is_stdout(p))
        .map(|p| (resolve(p), *p))
        .collect();
    resolved.iter().enumerate().find_map(|(i, (a, shown_a))| {
        resolved[i + 1..]
            .iter()
            .find(|(b, _)| a == b)
            .map(|(_, shown_b)| (*shown_a, *shown_b))
    })
}

fn is_stdout(path: &Path) -> bool {
    path == Path::new("-")
}

/// The path as the file system resolves it: links followed for the part that exists,
/// `.` and `..` removed from the rest. A target that does not exist yet resolves
/// through its folder, so `out/../fcr.csv` and `fcr.csv` agree before either is made.
fn resolve(path: &Path) -> PathBuf {
    if let Ok(resolved) = std::fs::canonicalize(path) {
        return resolved;
    }
    let absolute = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().map_or_else(|_| path.to_path_buf(), |dir| dir.join(path))
    };
    // The longest leading part that exists is resolved; the rest is appended as it is.
    let mut existing = absolute.clone();
    let mut rest = Vec::new();
    while !existing.exists() {
        match (existing.file_name().map(ToOwned::to_owned), existing.parent()) {
            (Some(name), Some(parent)) => {
                rest.push(name);
                existing = parent.to_path_buf();
            }
            _ => break,
        }
    }
    let mut resolved = std::fs::canonicalize(&existing).unwrap_or(existing);
    for name in rest.into_iter().rev() {
        resolved.push(name);
    }
    lexically_normal(&resolved)
}

fn lexically_normal(path: &Path) -> PathBuf {
    let mut normal = PathBuf::new();
    for component in path.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir => {
                normal.pop();
            }
            other => normal.push(other),
        }
    }
    normal
}

/// A file's identity beyond its name: a hard link shares it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct FileIdentity {
    device: u64,
    inode: u64,
}

impl FileIdentity {
    #[cfg(unix)]
    fn of(path: &Path) -> Option<Self> {
        use std::os::unix::fs::MetadataExt as _;
        std::fs::metadata(path).ok().map(|m| FileIdentity {
            device: m.dev(),
            inode: m.ino(),
        })
    }

    #[cfg(not(unix))]
    fn of(_path: &Path) -> Option<Self> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder_with_input() -> (tempfile::TempDir, PathBuf) {
        let dir = tempfile::tempdir().expect("temporary folder");
        let input = dir.path().join("fcr.csv");
        std::fs::write(&input, "time_s,range_m\n").expect("write input");
        (dir, input)
    }

    #[test]
    fn the_input_itself_is_refused_and_named() {
        let (_dir, input) = folder_with_input();
        let guard = InputGuard::of([&input]);
        let error = guard.check(&input).expect_err("refused");
        assert_eq!(error.input, input);
        assert!(
            error.to_string().contains("would write over the input"),
            "{error}"
        );
        assert!(error.to_string().contains("fcr.csv"), "{error}");
    }

    #[test]
    fn a_path_through_dot_dot_a_symlink_or_a_hard_link_is_the_same_file() {
        let (dir, input) = folder_with_input();
        let guard = InputGuard::of([&input]);
        std::fs::create_dir(dir.path().join("sub")).expect("sub folder");
        assert!(guard.check(&dir.path().join("sub/../fcr.csv")).is_err());
        assert!(guard.check(&dir.path().join("./fcr.csv")).is_err());
        #[cfg(unix)]
        {
            let link = dir.path().join("link.csv");
            std::os::unix::fs::symlink(&input, &link).expect("symlink");
            assert!(guard.check(&link).is_err(), "symlink");
            let hard = dir.path().join("hard.csv");
            std::fs::hard_link(&input, &hard).expect("hard link");
            assert!(guard.check(&hard).is_err(), "hard link");
            // A folder reached through a link resolves too.
            let linked_dir = dir.path().join("linked");
            std::os::unix::fs::symlink(dir.path(), &linked_dir).expect("folder link");
            assert!(guard.check(&linked_dir.join("fcr.csv")).is_err());
        }
    }

    #[test]
    fn other_files_stdout_and_devices_are_allowed() {
        let (dir, input) = folder_with_input();
        let guard = InputGuard::of([&input]);
        assert!(guard.check(&dir.path().join("results.csv")).is_ok());
        assert!(guard.check(&dir.path().join("new/../results.csv")).is_ok());
        assert!(guard.check(Path::new("-")).is_ok());
        #[cfg(unix)]
        assert!(guard.check(Path::new("/dev/null")).is_ok());
    }

    #[test]
    fn a_relative_input_matches_its_absolute_path() {
        let (_dir, input) = folder_with_input();
        let cwd = std::env::current_dir().expect("cwd");
        let relative = pathdiff(&input, &cwd);
        let guard = InputGuard::of([&relative]);
        assert!(guard.check(&input).is_err(), "{}", relative.display());
    }

    /// `target` relative to `base` through `..` steps.
    fn pathdiff(target: &Path, base: &Path) -> PathBuf {
        let ups = base.components().count() - 1;
        let mut relative = PathBuf::new();
        for _ in 0..ups {
            relative.push("..");
        }
        relative.join(target.strip_prefix("/").expect("absolute"))
    }

    #[test]
    fn an_input_inside_a_folder_to_be_emptied_is_found() {
        let (dir, input) = folder_with_input();
        let guard = InputGuard::of([&input]);
        assert_eq!(guard.first_inside(dir.path()), Some(input.as_path()));
        assert_eq!(guard.first_inside(&dir.path().join("results")), None);
    }

    #[test]
    fn two_outputs_naming_one_file_are_found() {
        let (dir, _input) = folder_with_input();
        let a = dir.path().join("out.csv");
        let b = dir.path().join("x/../out.csv");
        let c = dir.path().join("other.csv");
        assert_eq!(same_output_twice(&[&a, &c, &b]), Some((a.as_path(), b.as_path())));
        assert_eq!(same_output_twice(&[&a, &c, Path::new("-"), Path::new("-")]), None);
    }
}
