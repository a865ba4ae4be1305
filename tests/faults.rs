//! Faults (issue 10): an output directory that is missing or read-only, a full disk, an
//! interrupted run. Each gives a clear error and exit code; no partial or corrupted
//! output is left, and the file that was there before is intact.
//!
//! The read-only and full file systems are small tmpfs mounts, which need root (as in
//! CI); without root those two tests say so and pass over the mounts.

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

const REFERENCE: &str = include_str!("../designs/bangle-hearts.toml");
const BIG: &str = include_str!("../designs/fig3-koyali-rosettes.toml");
const OLD: &[u8] = b"the previous file, which must survive\n";

struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("alankar-faults-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("ref.toml"), REFERENCE).unwrap();
        std::fs::write(dir.join("big.toml"), BIG).unwrap();
        Self(dir)
    }
    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A tmpfs of `size` mounted at `dir` (read-only with `ro`), unmounted when dropped.
struct Tmpfs(PathBuf);

impl Tmpfs {
    /// None without root.
    fn mount(dir: &Path, size: &str, ro: bool) -> Option<Self> {
        let uid = Command::new("id").arg("-u").output().ok()?;
        if String::from_utf8_lossy(&uid.stdout).trim() != "0" {
            eprintln!("not root: the tmpfs cases are passed over");
            return None;
        }
        std::fs::create_dir_all(dir).unwrap();
        let opts = format!("size={size}{}", if ro { ",ro" } else { "" });
        let out = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &opts, "tmpfs"])
            .arg(dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "mount: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        Some(Self(dir.to_path_buf()))
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

fn alankar(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_alankar"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The names in `dir`, hidden ones included.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_missing_directory_is_refused_before_the_build() {
    let s = Scratch::new("missing");
    for args in [
        vec!["build", "ref.toml", "-o", "no/such/dir/ref.stl"],
        vec![
            "build",
            "ref.toml",
            "-o",
            "ref.stl",
            "--report",
            "no/r.json",
        ],
        vec![
            "build",
            "ref.toml",
            "-o",
            "ref.stl",
            "--preview",
            "no/p.png",
        ],
        vec!["render", "ref.toml", "--png", "no/p.png"],
    ] {
        let out = alankar(&args, &s.0);
        assert_eq!(out.status.code(), Some(4), "{args:?}: {}", stderr(&out));
        let e = stderr(&out);
        assert!(
            e.contains("cannot write") && e.contains("does not exist"),
            "{e}"
        );
        // Nothing written, not even the outputs whose directories exist.
        assert_eq!(names(&s.0), ["big.toml", "ref.toml"], "{args:?}");
    }
    // A directory where the file should go.
    std::fs::create_dir(s.path("taken.stl")).unwrap();
    let out = alankar(&["build", "ref.toml", "-o", "taken.stl"], &s.0);
    assert_eq!(out.status.code(), Some(4));
    assert!(
        stderr(&out).contains("it is a directory"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn a_read_only_or_full_file_system_keeps_the_previous_file() {
    let s = Scratch::new("fs");
    let Some(ro) = Tmpfs::mount(&s.path("ro"), "64k", false) else {
        return;
    };
    // Put the previous file in, then remount read-only.
    std::fs::write(s.path("ro/ref.stl"), OLD).unwrap();
    let remount = Command::new("mount")
        .args(["-o", "remount,ro"])
        .arg(&ro.0)
        .status()
        .unwrap();
    assert!(remount.success());
    let out = alankar(&["build", "ref.toml", "-o", "ro/ref.stl"], &s.0);
    assert_eq!(out.status.code(), Some(4), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("Read-only file system"),
        "{}",
        stderr(&out)
    );
    assert_eq!(std::fs::read(s.path("ro/ref.stl")).unwrap(), OLD);
    assert_eq!(names(&s.path("ro")), ["ref.stl"]);

    // A disk too small for the STL (1.7 MB): the early probe passes, the write fails.
    let full = Tmpfs::mount(&s.path("full"), "64k", false).unwrap();
    std::fs::write(s.path("full/ref.stl"), OLD).unwrap();
    for format in ["ref.stl", "ref.3mf", "ref.obj"] {
        let target = format!("full/{format}");
        let out = alankar(
            &[
                "build",
                "ref.toml",
                "-o",
                &target,
                "--report",
                "full/ref.json",
            ],
            &s.0,
        );
        assert_eq!(out.status.code(), Some(4), "{format}: {}", stderr(&out));
        assert!(
            stderr(&out).contains("No space left on device"),
            "{}",
            stderr(&out)
        );
        // The previous STL is intact; nothing else was left (no report for a failed
        // solid, no temporary file).
        assert_eq!(std::fs::read(s.path("full/ref.stl")).unwrap(), OLD);
        assert_eq!(names(&full.0), ["ref.stl"], "{format}");
    }
    // A disk already full: refused before the build.
    let fill = vec![0u8; 60 * 1024];
    let _ = std::fs::write(s.path("full/fill"), &fill);
    let out = alankar(&["build", "ref.toml", "-o", "full/ref.stl"], &s.0);
    assert_eq!(out.status.code(), Some(4));
    assert!(
        stderr(&out).contains("No space left on device"),
        "{}",
        stderr(&out)
    );
    assert!(
        !String::from_utf8_lossy(&out.stdout).contains("triangles"),
        "it built first"
    );
    assert_eq!(std::fs::read(s.path("full/ref.stl")).unwrap(), OLD);
    drop(full);
    drop(ro);
}

/// Interrupts a build of the 432-motif bangle (written as ASCII STL, ~43 MB) after
/// `delay`, with `signal`.
fn interrupted(s: &Scratch, signal: &str, delay: Duration) -> (Option<i32>, String) {
    std::fs::write(s.path("big.stl"), OLD).unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_alankar"))
        .args([
            "build", "big.toml", "-o", "big.stl", "--ascii", "--report", "big.json",
        ])
        .current_dir(&s.0)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(delay);
    let _ = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .stderr(Stdio::null())
        .status();
    let out = child.wait_with_output().unwrap();
    (out.status.code(), stderr(&out))
}

#[test]
fn an_interrupted_build_leaves_each_output_complete_or_as_it_was() {
    let s = Scratch::new("signal");
    // How long the whole run takes here, so the signals land across it, writing too:
    // the quickest of three (the other tests of this file share the machine at first,
    // and a run timed while they do would send the signals after most runs ended).
    let whole = (0..3)
        .map(|_| {
            let t = std::time::Instant::now();
            let out = alankar(&["build", "big.toml", "-o", "whole.stl", "--ascii"], &s.0);
            assert!(out.status.success(), "{}", stderr(&out));
            t.elapsed()
        })
        .min()
        .expect("three runs");
    let complete = std::fs::read(s.path("whole.stl")).unwrap();
    std::fs::remove_file(s.path("whole.stl")).unwrap();
    let (mut stopped, mut finished) = (0, 0);
    for (k, signal) in ["-INT", "-TERM"].iter().cycle().take(12).enumerate() {
        let delay = whole.mul_f64(0.3 + 0.8 * k as f64 / 11.0);
        let (code, e) = interrupted(&s, signal, delay);
        let now = std::fs::read(s.path("big.stl")).unwrap();
        match code {
            Some(130) => {
                stopped += 1;
                assert!(e.contains("interrupted"), "{e}");
                // Stopped before the rename: the old file; after: the complete one.
                assert!(
                    now == OLD || now == complete,
                    "{signal} at {delay:?}: a partial file"
                );
            }
            Some(0) => {
                finished += 1;
                assert_eq!(now, complete);
            }
            other => panic!("{signal} at {delay:?}: exit {other:?}: {e}"),
        }
        let left: Vec<String> = names(&s.0)
            .into_iter()
            .filter(|n| n.contains(".tmp"))
            .collect();
        assert!(left.is_empty(), "{signal} at {delay:?} left {left:?}");
        let _ = std::fs::remove_file(s.path("big.json"));
    }
    assert!(
        stopped >= 6,
        "only {stopped} of 12 runs were stopped ({finished} finished)"
    );
}

#[test]
fn abandoned_writes_are_removed_and_never_renamed_into_place() {
    // A write in flight when the process is interrupted: the handler's call lands
    // between the temporary file's bytes and its rename.
    let s = Scratch::new("abandon");
    let target = s.path("out.stl");
    std::fs::write(&target, OLD).unwrap();
    let mesh =
        alankar::pipeline::build(&alankar::design::parse(REFERENCE, "ref.toml").unwrap()).unwrap();
    let checks = mesh.report.checks.clone();
    let meta = alankar::export::Meta::new("out", "22k", "");
    let bytes = alankar::export::solid_bytes(
        "out.stl",
        alankar::export::Format::Stl,
        &mesh.mesh,
        &checks,
        &meta,
    )
    .unwrap();
    let dir = s.0.clone();
    let during = std::thread::spawn(move || {
        // Wait for the temporary file to appear, then interrupt.
        for _ in 0..2000 {
            if names(&dir).iter().any(|n| n.contains(".tmp")) {
                return alankar::export::abandon_writes();
            }
            std::thread::sleep(Duration::from_micros(200));
        }
        0
    });
    let mut slow = Vec::new();
    for _ in 0..40 {
        slow.extend_from_slice(&bytes);
    }
    let result = alankar::export::write_bytes(&target, &slow);
    let removed = during.join().unwrap();
    assert_eq!(removed, 1, "the temporary file was not seen in flight");
    let e = result.unwrap_err().to_string();
    assert!(e.contains("interrupted"), "{e}");
    assert_eq!(std::fs::read(&target).unwrap(), OLD);
    assert_eq!(names(&s.0), ["big.toml", "out.stl", "ref.toml"]);
    // Once interrupted, no write starts.
    let e = alankar::export::write_bytes(&s.path("new.stl"), b"x")
        .unwrap_err()
        .to_string();
    assert!(e.contains("interrupted"), "{e}");
    assert!(!s.path("new.stl").exists());
}
