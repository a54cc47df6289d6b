//! Posture snapshots: three panels of the robot drawn from its collision shapes, whose
//! pixels are equal where the posture is equal and differ only where it changed; and
//! `mantra plot` drawing them for a real run from any current folder, with a clear error
//! when the run's robot description is gone.

use std::path::Path;
use std::process::Command;

use mantra::experiment::{self, RunOptions};
use mantra::figures::snapshot::{Snapshots, TITLE_HEIGHT};
use mantra::kinematics::{BaseKind, Model, Postures};
use mantra::plot::render_png;
use mantra::scenario::Scenario;
use mantra::scene::{Posture, RobotShapes};

fn decode(png_bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    (info.width, info.height, buf)
}

#[test]
fn panels_differ_exactly_where_the_posture_changed() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let urdf = root.join("robots/centauro/centauro.urdf");
    let model = Model::from_urdf_file(&urdf, BaseKind::Floating).unwrap();
    let shapes = RobotShapes::from_urdf_file(&urdf, &model).unwrap();
    let postures = Postures::read(&root.join("robots/centauro/postures.yaml")).unwrap();
    let home = postures.configuration(&model, "home").unwrap();
    let mut moved = home.clone();
    // The right shoulder and elbow turn: only the right arm moves.
    for (joint, delta) in [("j_arm2_1", 0.6), ("j_arm2_4", -0.5)] {
        moved.joints[model.joint_index(joint).unwrap()] += delta;
    }
    let panel = |c: &mantra::kinematics::Configuration| {
        (
            "posture".to_string(),
            Posture {
                t: 0.0,
                configuration: c.clone(),
            },
            None,
        )
    };
    let snapshots = Snapshots::new(
        &model,
        &shapes,
        &[panel(&home), panel(&home), panel(&moved)],
        &[model.link_id("arm2_8").unwrap()],
    )
    .unwrap();
    let (w, h, pixels) = decode(&render_png(&snapshots).unwrap());
    let panel_w = 2 * snapshots.view_width((w, h));
    let px = |panel: u32, x: u32, y: u32| {
        let i = ((y * w + panel * panel_w + x) * 3) as usize;
        [pixels[i], pixels[i + 1], pixels[i + 2]]
    };
    // The shapes that moved, and their pixel boxes in the third panel's views (before and
    // after the motion).
    let frames = snapshots.layout((w, h));
    let mut boxes = Vec::new();
    for (i, (link, after)) in snapshots.panels[2].shapes.iter().enumerate() {
        let before = &snapshots.panels[0].shapes[i].1;
        let moved = before.iter().zip(after).any(|(a, b)| (a - b).norm() > 1e-9);
        assert_eq!(moved, link.starts_with("arm2_"), "{link}");
        if !moved {
            continue;
        }
        for f in frames.iter().filter(|f| f.panel == 2) {
            let pts: Vec<(i32, i32)> = before.iter().chain(after).map(|p| f.to_pixel(p)).collect();
            let x0 = pts.iter().map(|p| p.0).min().unwrap() - 2 - (2 * panel_w) as i32;
            let x1 = pts.iter().map(|p| p.0).max().unwrap() + 2 - (2 * panel_w) as i32;
            let y0 = pts.iter().map(|p| p.1).min().unwrap() - 2;
            let y1 = pts.iter().map(|p| p.1).max().unwrap() + 2;
            boxes.push((x0, x1, y0, y1));
        }
    }
    let mut robot_pixels = 0;
    let mut changed = 0;
    for y in TITLE_HEIGHT..h {
        for x in 0..panel_w {
            let (a, b, c) = (px(0, x, y), px(1, x, y), px(2, x, y));
            // Anti-aliased edges may differ by a few levels between panels.
            let differ = |p: [u8; 3], q: [u8; 3]| p.iter().zip(&q).any(|(u, v)| u.abs_diff(*v) > 8);
            assert!(
                !differ(a, b),
                "equal postures differ at ({x}, {y}): {a:?} {b:?}"
            );
            robot_pixels += usize::from(a != [255, 255, 255]);
            if differ(a, c) {
                changed += 1;
                let (xi, yi) = (x as i32, y as i32);
                assert!(
                    boxes
                        .iter()
                        .any(|&(x0, x1, y0, y1)| (x0..=x1).contains(&xi) && (y0..=y1).contains(&yi)),
                    "pixel ({x}, {y}) changed outside the moved links"
                );
            }
        }
    }
    assert!(robot_pixels > 5000, "only {robot_pixels} drawn pixels");
    assert!(changed > 300, "only {changed} pixels changed");
}

#[test]
fn mantra_plot_draws_the_snapshots_from_any_folder_and_names_a_missing_urdf() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let s = Scenario::load_with_overrides(
        &root.join("scenarios/sm_prescrewing.yaml"),
        &[
            "control.duration=0.5".to_string(),
            "control.switch_time=0.2".to_string(),
        ],
    )
    .unwrap();
    let run = dir.path().join("run");
    experiment::run(
        &s,
        &RunOptions {
            out: run.clone(),
            joints: false,
            progress: false,
            cache_dir: Some(dir.path().join("cache")),
            observers: Default::default(),
        },
    )
    .unwrap();
    let postures = std::fs::read_to_string(run.join("postures.csv")).unwrap();
    // Start, switch and end.
    assert_eq!(postures.lines().count(), 1 + 3, "{postures}");
    let elsewhere = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_mantra"))
        .current_dir(elsewhere.path())
        .args(["plot", run.to_str().unwrap(), "-o", "f.svg"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(elsewhere.path().join("f.svg")).unwrap();
    for label in ["start, t = 0.00 s", "switch, t = 0.20 s", "end, t = 0.50 s"] {
        assert!(svg.contains(label), "{label}");
    }
    assert!(svg.contains("side (x, z)") && svg.contains("top (x, y)"));

    // The robot description moved away: the error names the key, the file and the way out.
    let yaml = std::fs::read_to_string(run.join("scenario.yaml")).unwrap();
    let urdf = s.robot.urdf.display().to_string();
    assert!(yaml.contains(&urdf), "{yaml}");
    std::fs::write(
        run.join("scenario.yaml"),
        yaml.replace(&urdf, "/nowhere/robot.urdf"),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_mantra"))
        .args(["plot", run.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let run_dir = run.display();
    assert_eq!(
        String::from_utf8_lossy(&out.stderr).trim(),
        format!(
            "error: {run_dir}/scenario.yaml: key `robot.urdf`: the run's robot description /nowhere/robot.urdf is gone (moved or deleted): put it back, or plot without posture snapshots by removing {run_dir}/postures.csv"
        )
    );
}
