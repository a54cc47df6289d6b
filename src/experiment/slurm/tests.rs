//! Unit tests of the Slurm back-end: the scripts, the options, the parsers.

use std::path::PathBuf;

use super::script::set_executable;
use super::state::natural_key;
use super::*;

fn job() -> SlurmJob {
    SlurmJob {
        mantra: PathBuf::from("/opt/mantra/bin/mantra"),
        sweep: PathBuf::from("/home/ana/sweeps/switch time.yaml"),
        out: PathBuf::from("/scratch/ana/switch_time"),
        name: "switch time".into(),
        runs: 10,
        shards: 4,
        partition: Some("short".into()),
        time: Some(SlurmTime::parse("01:30:00").unwrap()),
        cpus_per_task: 2,
    }
}

#[test]
fn the_array_script_has_one_task_per_shard_and_runs_its_shard() {
    let job = job();
    job.validate().unwrap();
    let script = job.array_script();
    let lines: Vec<&str> = script.lines().collect();
    assert_eq!(lines[0], "#!/bin/bash");
    let sbatch: Vec<&str> = lines
        .iter()
        .copied()
        .filter(|l| l.starts_with("#SBATCH"))
        .collect();
    assert_eq!(
        sbatch,
        [
            "#SBATCH --job-name=mantra-switch-time",
            "#SBATCH --array=0-3",
            "#SBATCH --ntasks=1",
            "#SBATCH --cpus-per-task=2",
            "#SBATCH --partition=short",
            "#SBATCH --time=01:30:00",
            "#SBATCH --output=/scratch/ana/switch_time/slurm/array-%A_%a.log",
        ]
    );
    // sbatch reads #SBATCH lines only before the first command: nothing but comments
    // and blank lines before the last of them.
    let last = lines
        .iter()
        .rposition(|l| l.starts_with("#SBATCH"))
        .unwrap();
    assert!(lines[1..last].iter().all(|l| l.starts_with('#')));
    assert!(script.contains("if [ \"${SLURM_ARRAY_TASK_COUNT:-}\" != 4 ]; then"));
    assert!(script.ends_with(
        "exec /opt/mantra/bin/mantra sweep '/home/ana/sweeps/switch time.yaml' \\\n    \
         --shard \"$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT\" \\\n    \
         --out /scratch/ana/switch_time --resume -j 2\n"
    ));
}

#[test]
fn the_collect_script_merges_the_output_folder() {
    let mut job = job();
    job.time = None;
    job.partition = None;
    let script = job.collect_script();
    let sbatch: Vec<&str> = script
        .lines()
        .filter(|l| l.starts_with("#SBATCH"))
        .collect();
    assert_eq!(
        sbatch,
        [
            "#SBATCH --job-name=mantra-switch-time-collect",
            "#SBATCH --ntasks=1",
            "#SBATCH --cpus-per-task=1",
            "#SBATCH --output=/scratch/ana/switch_time/slurm/collect-%j.log",
        ]
    );
    assert!(
        script.ends_with("exec /opt/mantra/bin/mantra sweep collect /scratch/ana/switch_time\n")
    );
    assert_eq!(
        job.collect_submit_args("4711"),
        [
            "--parsable",
            "--dependency=afterany:4711",
            "/scratch/ana/switch_time/slurm/collect.sbatch"
        ]
    );
    let submit = job.submit_script();
    assert!(submit.contains(
        "collect=$(sbatch --parsable --dependency=afterany:\"$array\" \
         /scratch/ana/switch_time/slurm/collect.sbatch)"
    ));
    assert!(submit.contains(
        "rm -f /scratch/ana/switch_time/summary.shard-*-of-*.csv \
         /scratch/ana/switch_time/summary.csv"
    ));
}

#[test]
fn bad_options_are_named() {
    let with = |f: &dyn Fn(&mut SlurmJob)| {
        let mut j = job();
        f(&mut j);
        j.validate().unwrap_err().to_string()
    };
    assert_eq!(
        with(&|j| j.shards = 11),
        "--shards 11: expected 1 to 10 for a sweep of 10 runs"
    );
    assert_eq!(
        with(&|j| j.shards = 0),
        "--shards 0: expected 1 to 10 for a sweep of 10 runs"
    );
    assert_eq!(
        with(&|j| j.cpus_per_task = 0),
        "--cpus-per-task 0: a task needs at least one CPU"
    );
    assert!(with(&|j| j.partition = Some("a b".into())).starts_with("--partition `a b`"));
    let e = with(&|j| j.out = PathBuf::from("/scratch/my sweep"));
    assert!(
        e.starts_with("/scratch/my sweep: an #SBATCH line cannot hold white space"),
        "{e}"
    );
    let e = with(&|j| j.out = PathBuf::from("/scratch/100%"));
    assert!(e.contains("`%`"), "{e}");
    let e = with(&|j| j.out = PathBuf::from("relative"));
    assert_eq!(e, "relative: expected an absolute path");
}

#[test]
fn times_parse_in_slurm_formats_only() {
    let t = |s: &str| SlurmTime::parse(s).map(|t| t.to_string());
    assert_eq!(t("01:30:00").unwrap(), "01:30:00");
    assert_eq!(t("100:00:00").unwrap(), "100:00:00");
    assert_eq!(t("2-04:00:09").unwrap(), "2-04:00:09");
    assert_eq!(t("0-00:00:30").unwrap(), "00:00:30");
    for bad in [
        "90",
        "1:30",
        "01:60:00",
        "01:00:60",
        "1-24:00:00",
        "00:00:00",
        "1h",
        "01:3:00",
        "-01:00:00",
        "01:00:00:00",
        " 01:00:00",
        "",
    ] {
        let e = SlurmTime::parse(bad).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!("--time `{bad}`: expected HH:MM:SS or D-HH:MM:SS")),
            "{bad}: {e}"
        );
    }
}

#[test]
fn shell_quoting_keeps_plain_paths_and_quotes_the_rest() {
    assert_eq!(shell_quote("/a/b-c_d.yaml"), "/a/b-c_d.yaml");
    assert_eq!(shell_quote("/a b/c"), "'/a b/c'");
    assert_eq!(shell_quote("it's"), r"'it'\''s'");
    assert_eq!(shell_quote("$HOME"), "'$HOME'");
    assert_eq!(shell_quote(""), "''");
}

#[test]
fn job_ids_and_states_parse() {
    assert_eq!(parse_job_id("123\n").as_deref(), Some("123"));
    assert_eq!(parse_job_id("123;cluster\n").as_deref(), Some("123"));
    assert_eq!(parse_job_id("Submitted batch job 123"), None);
    assert_eq!(parse_job_id(""), None);
    let scontrol = "JobId=8 ArrayJobId=7 ArrayTaskId=1 JobName=x JobState=FAILED \
                    Reason=NonZeroExitCode ExitCode=1:0 RunTime=00:00:03\n\
                    JobId=7 ArrayJobId=7 ArrayTaskId=0 JobName=x JobState=COMPLETED \
                    ExitCode=0:0\n\
                    JobId=9 JobName=x-collect ArrayJobId=N/A JobState=COMPLETED ExitCode=0:0\n";
    let states = parse_scontrol_jobs(scontrol);
    let ids: Vec<(&str, &str, &str)> = states
        .iter()
        .map(|s| (s.id.as_str(), s.state.name(), s.exit_code.as_str()))
        .collect();
    assert_eq!(
        ids,
        [
            ("7_1", "FAILED", "1:0"),
            ("7_0", "COMPLETED", "0:0"),
            ("9", "COMPLETED", "0:0")
        ]
    );
    let sacct = "7_0|COMPLETED|0:0\n7_1|CANCELLED by 0|0:15\n9|COMPLETED|0:0\n";
    let states = parse_sacct_jobs(sacct);
    assert_eq!(states[1].state, SlurmState::Cancelled);
    assert_eq!(SlurmState::parse("NODE_FAIL"), SlurmState::NodeFail);
    assert_eq!(SlurmState::parse("REQUEUED").to_string(), "REQUEUED");
    assert!(states[0].is_completed() && states[0].is_array_task() && !states[2].is_array_task());
    assert_eq!(states[1].exit_code, "0:15");
    assert!(natural_key("7_10") > natural_key("7_9"));
}

#[test]
fn programs_are_found_on_the_path_only() {
    let dir = tempfile::tempdir().unwrap();
    let path = std::env::join_paths([dir.path()]).unwrap();
    let e = find_program("sbatch", Some(&path)).unwrap_err().to_string();
    assert!(
        e.starts_with(&format!(
            "`sbatch` is not on the PATH ({}): --slurm submits",
            dir.path().display()
        )),
        "{e}"
    );
    let sbatch = dir.path().join("sbatch");
    std::fs::write(&sbatch, "#!/bin/sh\n").unwrap();
    // Not executable yet.
    assert!(find_program("sbatch", Some(&path)).is_err());
    set_executable(&sbatch).unwrap();
    assert_eq!(find_program("sbatch", Some(&path)).unwrap(), sbatch);
    assert!(find_program("sbatch", None).is_err());
}
