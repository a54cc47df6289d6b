//! `mantra sweep --slurm --wait` on a real Slurm: a one-node cluster on this machine
//! (munged, slurmctld and slurmd with a throw-away configuration, loopback and their own
//! ports, every state folder under a temporary folder), started and stopped by this test.
//! The collected `summary.csv` equals a local `mantra sweep` of the same file run for
//! run; an array task whose run fails leaves that run marked failed and the rest reported;
//! a cancelled task that never ran leaves a shard without summary, which collect names
//! while still reporting every run; submitting again resumes.
//!
//! It needs Debian's `slurm-wlm` and `munge` (`.ci/run` installs them). When they are
//! missing the test fails if `CI` or `MANTRA_REQUIRE_SLURM` is set (with the installer's
//! output from the file named by `MANTRA_SLURM_INSTALL_LOG`), and otherwise prints why
//! and passes.

use crate::common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The programs the test starts or mantra calls.
const PROGRAMS: [&str; 8] = [
    "munged",
    "slurmctld",
    "slurmd",
    "sbatch",
    "squeue",
    "scontrol",
    "sinfo",
    "scancel",
];

/// `program` on the PATH or in the sbin folders (daemons live there).
fn which(program: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain(["/usr/sbin", "/usr/local/sbin", "/sbin"].map(PathBuf::from))
        .map(|d| d.join(program))
        .find(|p| p.is_file())
}

/// The Slurm programs, or why the test cannot run (a panic in CI).
fn slurm_programs() -> Option<Vec<PathBuf>> {
    let found: Vec<Option<PathBuf>> = PROGRAMS.iter().map(|p| which(p)).collect();
    let missing: Vec<&str> = PROGRAMS
        .iter()
        .zip(&found)
        .filter(|(_, f)| f.is_none())
        .map(|(p, _)| *p)
        .collect();
    if missing.is_empty() {
        return Some(found.into_iter().flatten().collect());
    }
    let reason = format!(
        "Slurm is not installed here (missing {}); install Debian's slurm-wlm and munge \
         (apt-get install slurm-wlm munge), as .ci/run does",
        missing.join(", ")
    );
    let required = std::env::var_os("CI").is_some()
        || std::env::var_os("MANTRA_REQUIRE_SLURM").is_some_and(|v| v != "0");
    if required {
        let log = std::env::var_os("MANTRA_SLURM_INSTALL_LOG")
            .map(PathBuf::from)
            .map(|p| match std::fs::read_to_string(&p) {
                Ok(text) => format!("\n{}:\n{text}", p.display()),
                Err(e) => format!("\n{}: {e}", p.display()),
            })
            .unwrap_or_default();
        panic!("{reason} (required: CI or MANTRA_REQUIRE_SLURM is set){log}");
    }
    eprintln!("skipping the Slurm test: {reason}");
    None
}

/// A daemon started in the foreground by the test.
struct Daemon {
    name: &'static str,
    child: Child,
    pid_file: PathBuf,
}

impl Daemon {
    /// SIGTERM to the pid in its pid file (its child id if the file is missing), then up
    /// to 10 s for it to exit, then SIGKILL.
    fn stop(&mut self) {
        if self.child.try_wait().ok().flatten().is_some() {
            return;
        }
        let pid = std::fs::read_to_string(&self.pid_file)
            .ok()
            .and_then(|t| t.trim().parse::<u32>().ok())
            .unwrap_or(self.child.id());
        let _ = Command::new("kill")
            .args(["-TERM", &pid.to_string()])
            .status();
        let deadline = Instant::now() + Duration::from_secs(10);
        while Instant::now() < deadline {
            if self.child.try_wait().ok().flatten().is_some() {
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        eprintln!("{} ignored SIGTERM: killing it", self.name);
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A one-node Slurm cluster under a temporary folder; dropping it stops the daemons.
struct Cluster {
    dir: tempfile::TempDir,
    conf: PathBuf,
    programs: Vec<PathBuf>,
    daemons: Vec<Daemon>,
}

impl Drop for Cluster {
    fn drop(&mut self) {
        for daemon in self.daemons.iter_mut().rev() {
            daemon.stop();
        }
        if std::thread::panicking() {
            eprint!("{}", self.logs());
        }
    }
}

fn free_port() -> std::net::TcpListener {
    std::net::TcpListener::bind("127.0.0.1:0").unwrap()
}

fn command_output(program: &str, args: &[&str]) -> String {
    Command::new(program)
        .args(args)
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default()
}

impl Cluster {
    fn logs(&self) -> String {
        let mut out = String::new();
        if let Ok(entries) = std::fs::read_dir(self.dir.path().join("log")) {
            for entry in entries.flatten() {
                let text = std::fs::read_to_string(entry.path()).unwrap_or_default();
                let tail: Vec<&str> = text.lines().rev().take(30).collect();
                out.push_str(&format!("--- {}\n", entry.path().display()));
                for line in tail.iter().rev() {
                    out.push_str(line);
                    out.push('\n');
                }
            }
        }
        out
    }

    fn start_daemon(&mut self, name: &'static str, program: &Path, args: &[String]) {
        let log = self.dir.path().join("log");
        let child = Command::new(program)
            .args(args)
            .env("SLURM_CONF", &self.conf)
            .stdin(Stdio::null())
            .stdout(std::fs::File::create(log.join(format!("{name}.stdout"))).unwrap())
            .stderr(std::fs::File::create(log.join(format!("{name}.stderr"))).unwrap())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {}: {e}", program.display()));
        let pid_file = self.dir.path().join("run").join(format!("{name}.pid"));
        self.daemons.push(Daemon {
            name,
            child,
            pid_file,
        });
    }

    /// Fails with the logs when a daemon has exited.
    fn check_daemons(&mut self) {
        for d in &mut self.daemons {
            if let Ok(Some(status)) = d.child.try_wait() {
                panic!("{} exited ({status})", d.name);
            }
        }
    }

    /// Writes the configuration, starts munged, slurmctld and slurmd, and waits until the
    /// node is idle.
    fn start(programs: &[PathBuf]) -> Cluster {
        let program =
            |name: &str| programs[PROGRAMS.iter().position(|p| *p == name).unwrap()].clone();
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().to_path_buf();
        for sub in ["state", "spool", "log", "run"] {
            std::fs::create_dir_all(root.join(sub)).unwrap();
        }
        let host = command_output("hostname", &["-s"]);
        let host = if host.is_empty() {
            std::fs::read_to_string("/proc/sys/kernel/hostname")
                .unwrap()
                .trim()
                .to_string()
        } else {
            host
        };
        let user = command_output("id", &["-un"]);
        let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
        let memory_mb = std::fs::read_to_string("/proc/meminfo")
            .ok()
            .and_then(|t| {
                t.lines()
                    .find_map(|l| l.strip_prefix("MemTotal:"))
                    .and_then(|v| v.split_whitespace().next()?.parse::<u64>().ok())
            })
            .map_or(1000, |kb| kb / 1024);
        let (ctld_port, slurmd_port) = {
            let (a, b) = (free_port(), free_port());
            (
                a.local_addr().unwrap().port(),
                b.local_addr().unwrap().port(),
            )
        };
        let socket = root.join("run/munge.socket");
        let r = |sub: &str| root.join(sub).display().to_string();
        let conf_text = format!(
            "# A throw-away one-node cluster for mantra's Slurm test.\n\
             ClusterName=mantratest\n\
             SlurmctldHost={host}(127.0.0.1)\n\
             SlurmctldPort={ctld_port}\n\
             SlurmdPort={slurmd_port}\n\
             SlurmUser={user}\n\
             SlurmdUser={user}\n\
             AuthType=auth/munge\n\
             AuthInfo=socket={socket}\n\
             CredType=cred/munge\n\
             StateSaveLocation={state}\n\
             SlurmdSpoolDir={spool}\n\
             SlurmctldPidFile={run}/slurmctld.pid\n\
             SlurmdPidFile={run}/slurmd.pid\n\
             SlurmctldLogFile={log}/slurmctld.log\n\
             SlurmdLogFile={log}/slurmd.log\n\
             ProctrackType=proctrack/linuxproc\n\
             TaskPlugin=task/none\n\
             SelectType=select/cons_tres\n\
             SelectTypeParameters=CR_Core\n\
             SchedulerType=sched/backfill\n\
             AccountingStorageType=accounting_storage/none\n\
             JobAcctGatherType=jobacct_gather/none\n\
             JobCompType=jobcomp/none\n\
             MpiDefault=none\n\
             MailProg=/bin/true\n\
             ReturnToService=2\n\
             SlurmdParameters=config_overrides\n\
             NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={memory_mb} State=UNKNOWN\n\
             PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP\n",
            socket = socket.display(),
            state = r("state"),
            spool = r("spool"),
            run = r("run"),
            log = r("log"),
        );
        let conf = root.join("slurm.conf");
        std::fs::write(&conf, conf_text).unwrap();
        // A fresh munge key, readable by its owner only.
        let key = root.join("munge.key");
        let mut bytes = vec![0u8; 1024];
        std::fs::File::open("/dev/urandom")
            .unwrap()
            .read_exact(&mut bytes)
            .unwrap();
        std::fs::write(&key, &bytes).unwrap();
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&key, std::fs::Permissions::from_mode(0o600)).unwrap();
        }
        let mut cluster = Cluster {
            dir,
            conf: conf.clone(),
            programs: programs.to_vec(),
            daemons: Vec::new(),
        };
        let started = Instant::now();
        cluster.start_daemon(
            "munged",
            &program("munged"),
            &[
                "--foreground".into(),
                "--force".into(),
                format!("--socket={}", socket.display()),
                format!("--key-file={}", key.display()),
                format!("--pid-file={}/munged.pid", r("run")),
                format!("--log-file={}/munged.log", r("log")),
                format!("--seed-file={}/munged.seed", r("state")),
            ],
        );
        let deadline = Instant::now() + Duration::from_secs(20);
        while !socket.exists() {
            cluster.check_daemons();
            assert!(Instant::now() < deadline, "munged made no socket in 20 s");
            std::thread::sleep(Duration::from_millis(50));
        }
        let conf_arg = conf.display().to_string();
        cluster.start_daemon(
            "slurmctld",
            &program("slurmctld"),
            &["-D".into(), "-f".into(), conf_arg.clone()],
        );
        cluster.start_daemon(
            "slurmd",
            &program("slurmd"),
            &["-D".into(), "-f".into(), conf_arg],
        );
        let deadline = Instant::now() + Duration::from_secs(60);
        loop {
            cluster.check_daemons();
            let state = Command::new(program("sinfo"))
                .args(["-h", "-o", "%T"])
                .env("SLURM_CONF", &conf)
                .output()
                .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
                .unwrap_or_default();
            if state == "idle" {
                break;
            }
            assert!(
                Instant::now() < deadline,
                "the node is not idle after 60 s (sinfo: `{state}`)"
            );
            std::thread::sleep(Duration::from_millis(250));
        }
        eprintln!(
            "slurm test: munged, slurmctld and slurmd up, node idle in {:.1} s",
            started.elapsed().as_secs_f64()
        );
        cluster
    }

    /// Runs a Slurm client command (`scontrol`, `scancel`, `squeue`), returning its
    /// standard output; fails when it fails.
    fn client(&self, name: &str, args: &[&str]) -> String {
        let program = &self.programs[PROGRAMS.iter().position(|p| *p == name).unwrap()];
        let out = Command::new(program)
            .args(args)
            .env("SLURM_CONF", &self.conf)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{name} {}: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// Waits until the jobs `ids` (comma-separated) have left the queue.
    fn wait_for(&self, ids: &str) {
        let deadline = Instant::now() + Duration::from_secs(90);
        while !self.client("squeue", &["-h", "-j", ids]).trim().is_empty() {
            assert!(
                Instant::now() < deadline,
                "jobs {ids} still queued after 90 s"
            );
            std::thread::sleep(Duration::from_millis(250));
        }
    }

    /// Runs mantra with this cluster's configuration, failing after `limit`.
    fn mantra(&self, args: &[&str], limit: Duration) -> (i32, String, String) {
        let out = self.dir.path().join("mantra.stdout");
        let err = self.dir.path().join("mantra.stderr");
        let mut child = Command::new(env!("CARGO_BIN_EXE_mantra"))
            .args(args)
            .env("SLURM_CONF", &self.conf)
            .stdin(Stdio::null())
            .stdout(std::fs::File::create(&out).unwrap())
            .stderr(std::fs::File::create(&err).unwrap())
            .spawn()
            .unwrap();
        let deadline = Instant::now() + limit;
        let status = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break status;
            }
            if Instant::now() > deadline {
                let _ = child.kill();
                let _ = child.wait();
                panic!(
                    "mantra {} took more than {limit:?}:\n{}{}",
                    args.join(" "),
                    std::fs::read_to_string(&out).unwrap_or_default(),
                    std::fs::read_to_string(&err).unwrap_or_default()
                );
            }
            std::thread::sleep(Duration::from_millis(100));
        };
        (
            status.code().unwrap_or(-1),
            std::fs::read_to_string(&out).unwrap(),
            std::fs::read_to_string(&err).unwrap(),
        )
    }
}

/// The rows of a `summary.csv` file without the wall-clock columns.
fn deterministic_rows(path: &Path) -> Vec<Vec<String>> {
    common::deterministic_rows(&std::fs::read_to_string(path).unwrap())
}

/// The job ids in `submitted array job A (2 tasks) and collect job C (afterany:A); ...`.
fn job_ids(stdout: &str) -> (String, String) {
    let line = stdout
        .lines()
        .find(|l| l.starts_with("submitted array job "))
        .unwrap_or_else(|| panic!("no submission line in:\n{stdout}"));
    let words: Vec<&str> = line.split_whitespace().collect();
    let (array, collect) = (words[3].to_string(), words[9].to_string());
    assert_eq!(
        words[10].trim_end_matches(';'),
        format!("(afterany:{array})"),
        "{line}"
    );
    (array, collect)
}

#[test]
#[ignore = "study"]
fn a_sweep_on_a_real_slurm_cluster_collects_what_a_local_sweep_does() {
    let Some(programs) = slurm_programs() else {
        return;
    };
    let test_started = Instant::now();
    let cluster = Cluster::start(&programs);
    let work = tempfile::tempdir().unwrap();
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sm_prescrewing.yaml");
    let sweep = work.path().join("sweep.yaml");
    std::fs::write(
        &sweep,
        format!(
            "base: {}\nset: {{control.duration: 0.2}}\ngrid:\n  control.switch_time: [0.05, 0.1]\n\
             variants:\n  - {{control.hierarchy: switching}}\n  - {{control.hierarchy: position_first}}\n",
            base.display()
        ),
    )
    .unwrap();
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let limit = Duration::from_secs(120);

    // The same sweep on this machine.
    let local = work.path().join("local");
    let (code, stdout, err) = cluster.mantra(
        &["sweep", &s(&sweep), "-j", "2", "--out", &s(&local)],
        limit,
    );
    assert_eq!(code, 0, "{stdout}{err}");
    let expected = deterministic_rows(&local.join("summary.csv"));
    assert_eq!(expected.len(), 4);
    assert!(expected.iter().all(|r| r[2] == "completed"), "{expected:?}");

    // On the cluster: an array of 2 shards and the collect job.
    let out = work.path().join("cluster");
    let slurm_args = [
        "sweep".to_string(),
        s(&sweep),
        "--slurm".into(),
        "--shards".into(),
        "2".into(),
        "--time".into(),
        "00:10:00".into(),
        "--out".into(),
        s(&out),
        "--wait".into(),
    ];
    let slurm_args: Vec<&str> = slurm_args.iter().map(String::as_str).collect();
    let submitted = Instant::now();
    let (code, stdout, err) = cluster.mantra(&slurm_args, limit);
    assert_eq!(code, 0, "{stdout}{err}");
    eprintln!(
        "slurm test: first submission done in {:.1} s",
        submitted.elapsed().as_secs_f64()
    );
    let (array, collect) = job_ids(&stdout);
    for line in [
        format!("array task {array}_0: COMPLETED (exit 0:0)"),
        format!("array task {array}_1: COMPLETED (exit 0:0)"),
        format!("job {collect}: COMPLETED (exit 0:0)"),
        "4 runs (0 failed) in ".to_string(),
    ] {
        assert!(stdout.contains(&line), "no `{line}` in:\n{stdout}");
    }
    for row in &expected {
        assert!(
            stdout.contains(&row[1]),
            "the table lacks {}:\n{stdout}",
            row[1]
        );
    }
    assert_eq!(deterministic_rows(&out.join("summary.csv")), expected);
    let log = |name: String| std::fs::read_to_string(out.join("slurm").join(&name)).unwrap();
    for task in 0..2 {
        let text = log(format!("array-{array}_{task}.log"));
        assert!(text.contains("2 runs (0 resumed, 0 failed)"), "{text}");
        assert!(out.join(format!("summary.shard-{task}-of-2.csv")).is_file());
    }
    assert!(log(format!("collect-{collect}.log")).contains("collected 4 runs"));
    assert_eq!(
        log("jobs.txt".into()),
        format!("array {array}\ncollect {collect}\n")
    );

    // Run 1 (shard 1) cannot write its folder: task 1 fails, the run is marked failed,
    // the other three are reported; task 0 resumes both of its runs.
    let run1 = out.join(&expected[1][1]);
    std::fs::remove_dir_all(&run1).unwrap();
    std::fs::write(&run1, "in the way").unwrap();
    let (code, stdout, err) = cluster.mantra(&slurm_args, limit);
    assert_eq!(code, 1, "{stdout}{err}");
    let (array, collect) = job_ids(&stdout);
    for line in [
        format!("array task {array}_0: COMPLETED (exit 0:0)"),
        format!("array task {array}_1: FAILED (exit 1:0)"),
        format!("job {collect}: COMPLETED (exit 0:0)"),
        "4 runs (1 failed) in ".to_string(),
    ] {
        assert!(stdout.contains(&line), "no `{line}` in:\n{stdout}");
    }
    let rows = deterministic_rows(&out.join("summary.csv"));
    assert_eq!(rows.len(), 4);
    for k in [0, 2, 3] {
        assert_eq!(rows[k], expected[k], "run {k}");
    }
    assert_eq!(rows[1][..2], expected[1][..2]);
    assert_eq!(rows[1][2], "failed");
    assert!(rows[1][3].starts_with(&s(&run1)), "{:?}", rows[1]);
    assert!(log(format!("array-{array}_0.log")).contains("2 runs (2 resumed, 0 failed)"));
    assert!(log(format!("array-{array}_1.log")).contains("2 runs (1 resumed, 1 failed)"));

    // A task that never ran (cancelled while the partition was down): its shard wrote no
    // summary, yet collect reports every run: run 3 (completed before) from its folder,
    // run 1 (no folder) as failed; the collect job fails naming them.
    std::fs::remove_file(&run1).unwrap();
    cluster.client("scontrol", &["update", "PartitionName=test", "State=DOWN"]);
    let (code, stdout, err) = cluster.mantra(&slurm_args[..slurm_args.len() - 1], limit);
    assert_eq!(code, 0, "{stdout}{err}");
    let (array, collect) = job_ids(&stdout);
    cluster.client("scancel", &[&format!("{array}_1")]);
    cluster.client("scontrol", &["update", "PartitionName=test", "State=UP"]);
    cluster.wait_for(&format!("{array},{collect}"));
    let job = cluster.client("scontrol", &["-o", "show", "job", &collect]);
    assert!(job.contains("JobState=FAILED"), "{job}");
    let text = log(format!("collect-{collect}.log"));
    assert!(
        text.contains(&format!(
            "missing shard summaries: summary.shard-1-of-2.csv; runs without a summary \
             (marked failed in summary.csv): {}; finished runs of those shards, read from \
             their folders: {}",
            expected[1][1], expected[3][1]
        )),
        "{text}"
    );
    let rows = deterministic_rows(&out.join("summary.csv"));
    for k in [0, 2, 3] {
        assert_eq!(rows[k], expected[k], "run {k}");
    }
    assert_eq!(
        rows[1][2..4],
        [
            "failed",
            "did not finish: its shard wrote no summary.shard-1-of-2.csv"
        ]
    );

    // Submitting again resumes: only run 1 runs.
    let (code, stdout, err) = cluster.mantra(&slurm_args, limit);
    assert_eq!(code, 0, "{stdout}{err}");
    let (array, _) = job_ids(&stdout);
    assert!(log(format!("array-{array}_0.log")).contains("2 runs (2 resumed, 0 failed)"));
    assert!(log(format!("array-{array}_1.log")).contains("2 runs (1 resumed, 0 failed)"));
    assert_eq!(deterministic_rows(&out.join("summary.csv")), expected);
    drop(cluster);
    eprintln!(
        "slurm test: {:.1} s in all, daemons stopped",
        test_started.elapsed().as_secs_f64()
    );
}
