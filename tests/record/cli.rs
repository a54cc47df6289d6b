//! The recording commands as a user meets them: `--record` without the `record` feature
//! names the install command, `mantra view` without a viewer names the install commands of
//! the matching Rerun version, and with a (stand-in) viewer on the PATH opens the file.

use std::path::Path;
use std::process::Command;

use mantra::record::RERUN_VERSION;

#[test]
fn the_rerun_version_is_the_one_in_the_lock_file() {
    let lock =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.lock")).unwrap();
    assert!(
        lock.contains(&format!(
            "name = \"re_sdk\"\nversion = \"{RERUN_VERSION}\"\n"
        )),
        "Cargo.lock has another re_sdk than {RERUN_VERSION}"
    );
}

#[cfg(not(feature = "record"))]
#[test]
fn record_without_the_feature_names_the_install_command() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sm_prescrewing.yaml");
    for args in [
        vec!["run", scenario.to_str().unwrap(), "--record", "--out"],
        vec![
            "sweep",
            "scenarios/sweeps/switch_time.yaml",
            "--record",
            "--out",
        ],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_mantra"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(&args)
            .arg(dir.path())
            .output()
            .unwrap();
        assert!(!out.status.success());
        assert_eq!(
            String::from_utf8_lossy(&out.stderr).trim(),
            "error: --record needs mantra built with the `record` feature (Rerun recording): install it with `cargo install --path . --features record`"
        );
        // Nothing was run.
        assert!(!dir.path().join("trace.csv").exists());
    }
}

#[test]
fn view_names_the_matching_install_commands_or_opens_the_recording() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    std::fs::create_dir(&run).unwrap();
    // No recording: said so.
    let view = |path: &Path| {
        Command::new(env!("CARGO_BIN_EXE_mantra"))
            .env("PATH", path)
            .args(["view", run.to_str().unwrap()])
            .output()
            .unwrap()
    };
    let empty = dir.path().join("bin");
    std::fs::create_dir(&empty).unwrap();
    let out = view(&empty);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("no recording here: record the run with `mantra run SCENARIO --record`"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::write(run.join("recording.rrd"), b"RRF2").unwrap();
    let out = view(&empty);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        stderr.trim(),
        format!(
            "no Rerun viewer (`rerun`) on the PATH. Install the one matching the recording (Rerun {v}):\n  pip install rerun-sdk=={v}\nor\n  cargo install rerun-cli --version {v} --locked\nthen run `mantra view {}` again.",
            run.display(),
            v = RERUN_VERSION
        )
    );
    assert_eq!(RERUN_VERSION, "0.36.3");

    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // A stand-in viewer: reports a version and writes down what it was asked to open.
        let log = dir.path().join("opened.txt");
        let script = |version: &str| {
            format!(
                "#!/bin/sh\nif [ \"$1\" = --version ]; then echo 'rerun-cli {version} [rustc 1.95]'; exit 0; fi\necho \"$@\" > {}\n",
                log.display()
            )
        };
        let viewer = empty.join("rerun");
        std::fs::write(&viewer, script("0.30.0")).unwrap();
        std::fs::set_permissions(&viewer, std::fs::Permissions::from_mode(0o755)).unwrap();
        let out = view(&empty);
        assert!(!out.status.success());
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(&format!(
                "but the recording needs Rerun {RERUN_VERSION}; install it with\n  pip install rerun-sdk=={RERUN_VERSION}"
            )),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::write(&viewer, script(RERUN_VERSION)).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_mantra"))
            .env("PATH", &empty)
            .args(["view", run.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(
            std::fs::read_to_string(&log).unwrap().trim(),
            run.join("recording.rrd").display().to_string()
        );
    }
}
