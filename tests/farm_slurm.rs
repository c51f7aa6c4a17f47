//! The Slurm recipe of docs/farm.md on a real single-node cluster
//! (scripts/slurm-cluster.sh): an array of 4 shards with `--resume`, one
//! task interrupted with SIGTERM and requeued mid-render, then the job that
//! merges the manifests and verifies; the sequence must be byte-identical to
//! a single-process render of the same timeline.

mod common;

use common::farm::*;
use common::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// 1024 samples a pixel: about 0.16 s a frame on one thread here, so the
/// first task (frames 1, 5, ... 21) is still rendering when the SIGTERM
/// that follows its first frame lands (about 0.1 s later). At 64 samples
/// a frame took 12 ms once the visibility was traced once, and in 1 run
/// in 3 the task had finished all six frames by then: it exited 0, and
/// never said it was interrupted.
const SAMPLES: u32 = 1024;

/// The frames of shard 1 of 4 (interleaved).
const FIRST_SHARD: [u64; 6] = [1, 5, 9, 13, 17, 21];

fn cluster_script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/slurm-cluster.sh")
}

/// A running cluster, private to its directory; stopped when dropped, so
/// also when the test fails.
struct Cluster {
    dir: PathBuf,
}

impl Cluster {
    /// Start one in `dir`, or say why this machine cannot.
    fn start(dir: &Path) -> Result<Cluster, String> {
        let output = Command::new(cluster_script())
            .args(["start", path(dir)])
            .output()
            .unwrap();
        match output.status.code() {
            Some(0) => Ok(Cluster {
                dir: dir.to_path_buf(),
            }),
            // The script's "cannot run here" (no root, no Slurm).
            Some(77) => Err(stderr(&output).trim().to_owned()),
            _ => panic!("the Slurm cluster did not start:\n{}", stderr(&output)),
        }
    }

    /// A Slurm command (or a script running some) talking to this cluster.
    fn command(&self, program: impl AsRef<std::ffi::OsStr>) -> Command {
        let mut command = Command::new(program);
        command.env("SLURM_CONF", self.dir.join("slurm.conf"));
        command
    }

    fn scontrol(&self, args: &[&str]) -> Output {
        self.command("scontrol").args(args).output().unwrap()
    }

    /// A field of `scontrol show job` (JobState, ExitCode ...), if Slurm
    /// knows the job.
    fn job_field(&self, job: &str, field: &str) -> Option<String> {
        let shown = self.scontrol(&["--oneliner", "show", "job", job]);
        let text = String::from_utf8_lossy(&shown.stdout).into_owned();
        let prefix = format!("{field}=");
        let value = text
            .split_whitespace()
            .find_map(|f| f.strip_prefix(&prefix));
        value.map(str::to_owned)
    }

    /// The queue and the controller's last log lines, for a failure message.
    fn report(&self) -> String {
        let queue = self.command("squeue").output().unwrap();
        let log = std::fs::read_to_string(self.dir.join("slurmctld.log")).unwrap_or_default();
        let tail: Vec<&str> = log.lines().rev().take(15).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        format!(
            "squeue:\n{}slurmctld.log:\n{}",
            String::from_utf8_lossy(&queue.stdout),
            tail.join("\n")
        )
    }

    /// Poll `probe` until it gives a value, failing after `limit`.
    fn wait_for<T>(&self, what: &str, limit: Duration, mut probe: impl FnMut() -> Option<T>) -> T {
        let start = Instant::now();
        loop {
            if let Some(value) = probe() {
                return value;
            }
            assert!(
                start.elapsed() < limit,
                "no {what} after {limit:?}\n{}",
                self.report()
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let stopped = Command::new(cluster_script())
            .args(["stop", path(&self.dir)])
            .status();
        if !stopped.is_ok_and(|status| status.success()) {
            eprintln!("could not stop the cluster in {}", self.dir.display());
        }
    }
}

/// `submit.sh`'s two job ids: the array's and the merge job's.
fn job_ids(submitted: &Output) -> (String, String) {
    let text = String::from_utf8_lossy(&submitted.stdout).into_owned();
    let ids: Vec<&str> = text
        .split(|c: char| !c.is_ascii_digit())
        .filter(|number| !number.is_empty())
        .collect();
    match ids[..] {
        [array, merge] => (array.to_owned(), merge.to_owned()),
        _ => panic!("submit.sh printed no two job ids: {text}"),
    }
}

#[test]
fn the_array_with_a_requeued_task_gives_one_run_s_bytes() {
    let work = tempfile::tempdir().unwrap();
    let work = work.path();
    let cluster = match Cluster::start(&work.join("cluster")) {
        Ok(cluster) => cluster,
        Err(why) => return unavailable(&format!("cannot start a Slurm cluster here: {why}")),
    };
    let timeline = farm_timeline(&work.join("farm.json"), SAMPLES);
    let reference = work.join("reference");
    let single = render(&timeline, &reference, &[]);
    assert!(single.status.success(), "{}", stderr(&single));

    for script in ["render.sbatch", "submit.sh"] {
        std::fs::write(work.join(script), recipe(script)).unwrap();
    }
    let out = work.join("out");
    let task_log = work.join("task-%a.log");
    // The cluster is one node of nproc CPUs: one CPU a task, and a log
    // each that a requeued run appends to.
    let submitted = cluster
        .command("bash")
        .arg("submit.sh")
        .args([
            path(&timeline),
            path(&out),
            "--array=1-4",
            "--cpus-per-task=1",
        ])
        .args([
            &format!("--output={}", path(&task_log)),
            "--open-mode=append",
        ])
        .current_dir(work)
        .env("PATH", path_with_hilight())
        .output()
        .unwrap();
    assert!(submitted.status.success(), "{}", stderr(&submitted));
    let (array, merge) = job_ids(&submitted);

    // Interrupt the first task mid-render, as a preemption would: Slurm
    // sends it SIGTERM and puts it back in the queue.
    let first_frame = out.join("exr/farm.0001.exr");
    let limit = Duration::from_secs(60);
    cluster.wait_for("first frame", limit, || first_frame.is_file().then_some(()));
    let task = format!("{array}_1");
    let requeue = cluster.scontrol(&["requeue", &task]);
    assert!(requeue.status.success(), "{}", stderr(&requeue));
    let pending = || (cluster.job_field(&task, "JobState")? == "PENDING").then_some(());
    cluster.wait_for("requeued task", Duration::from_secs(30), pending);
    // Slurm holds a requeued job for 121 s (Reason=BeginTime).
    let now = cluster.scontrol(&["update", &format!("JobId={task}"), "StartTime=now"]);
    assert!(now.status.success(), "{}", stderr(&now));

    let finished = || {
        let state = cluster.job_field(&merge, "JobState")?;
        let over = !["PENDING", "RUNNING", "COMPLETING", "CONFIGURING"].contains(&&*state);
        over.then_some(state)
    };
    let state = cluster.wait_for("end of the merge job", Duration::from_secs(90), finished);
    let merge_output = std::fs::read_to_string(work.join(format!("slurm-{merge}.out")));
    let merge_output = merge_output.unwrap_or_default();
    assert_eq!(state, "COMPLETED", "{merge_output}\n{}", cluster.report());
    assert!(merge_output.contains("complete"), "{merge_output}");

    let log = std::fs::read_to_string(work.join("task-1.log")).unwrap();
    assert!(log.contains("interrupted by SIGTERM"), "task 1 said: {log}");
    let (frames, resumed) = manifest_frames(&out.join("manifest.shard-1-of-4.json"));
    assert_eq!(frames, FIRST_SHARD);
    assert!(
        (1..FIRST_SHARD.len()).contains(&resumed),
        "the requeued task resumed {resumed} of its 6 frames, not some: done before the SIGTERM"
    );
    assert_same_files(&output_files(&out), &output_files(&reference));
    assert_eq!(
        normalized_manifest(&out.join("manifest.json")),
        normalized_manifest(&reference.join("manifest.json"))
    );
}
