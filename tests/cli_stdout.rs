//! A closed stdout (`hilight lobe | head -1`) ends a command quietly, with
//! the status it would have had: no panic, no exit 101, nothing on stderr
//! (ripgrep's convention). Output to a full disk is still an error.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

/// Run `hilight ARGS`, read its first line of stdout, close the pipe, and
/// return the exit code and stderr.
fn first_line_then_close(args: &[&str]) -> (Option<i32>, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hilight"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let mut first = String::new();
    {
        let mut stdout = BufReader::new(child.stdout.take().unwrap());
        stdout.read_line(&mut first).unwrap();
        // Dropping the reader closes the pipe while the command still writes.
    }
    let output = child.wait_with_output().unwrap();
    (
        output.status.code(),
        first,
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn lobe_into_a_closed_pipe_ends_quietly_with_success() {
    // 18,000 rows: far more than a pipe's buffer, so writes hit the closed end.
    let (code, first, stderr) = first_line_then_close(&["lobe", "--step", "0.01"]);
    assert!(
        first.starts_with("incidence_deg") || first.contains("exit_deg"),
        "{first}"
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stderr.is_empty(), "{stderr}");
}

#[test]
fn a_failing_command_keeps_its_status_when_stdout_closes() {
    // `verify` of an empty directory against a timeline prints a report of
    // 48 missing frames, then fails with 3 (incomplete): with stdout closed
    // before it writes, still 3, and its error, not a panic (101).
    let dir = tempfile::tempdir().unwrap();
    let timeline = concat!(env!("CARGO_MANIFEST_DIR"), "/sequences/default.json");
    let mut child = Command::new(env!("CARGO_BIN_EXE_hilight"))
        .args([
            "verify",
            dir.path().to_str().unwrap(),
            "--timeline",
            timeline,
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(3), "{stderr}");
    assert!(
        stderr.contains("incomplete") && !stderr.contains("panicked"),
        "{stderr}"
    );
}

#[cfg(target_os = "linux")]
#[test]
fn output_to_a_full_disk_is_an_error() {
    let full = std::fs::File::create("/dev/full").expect("/dev/full exists on Linux");
    let output = Command::new(env!("CARGO_BIN_EXE_hilight"))
        .args(["lobe"])
        .stdout(full)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("stdout") && !stderr.contains("panicked"),
        "{stderr}"
    );
}
