//! Human analysis benchmarks: statistics of 13 participants x 15 trials x 7 actions x 20
//! samples (issue 6: under 1 s), and streaming a 10-minute 60 Hz MVNX recording (under 5 s).

use std::collections::BTreeSet;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use mantra::human::DemonstratedTask;
use mantra::human::analysis::analyze;
use mantra::human::demonstrations::Demonstrations;
use mantra::human::motion::ArmSelection;
use mantra::human::mvnx::{mvnx_document, read_capture};
use mantra::human::synthetic::{Participant, demonstrate, trials};

fn analysis(c: &mut Criterion) {
    // 13 participants of different statures, their trials pooled (195 trials).
    let mut all: Option<Demonstrations> = None;
    for k in 0..13u64 {
        let p = Participant {
            task: DemonstratedTask::SM,
            stature: 1.55 + 0.03 * k as f64,
            trials: 15,
            seed: 100 + k,
        };
        let mut d = demonstrate(&p, 20).expect("synthetic demonstrations");
        for s in &mut d.samples {
            s.trial += 15 * k as usize;
        }
        match &mut all {
            None => all = Some(d),
            Some(a) => a.samples.extend(d.samples),
        }
    }
    let all = all.expect("13 participants");
    c.bench_function("analyze 13 x 15 trials x 7 actions x 20 samples", |b| {
        b.iter(|| analyze(black_box(&all)).expect("analysis"))
    });
}

fn mvnx(c: &mut Criterion) {
    // A 10-minute recording: the synthetic trial repeated until 36000 frames, as one file.
    let p = Participant {
        task: DemonstratedTask::C5,
        stature: 1.75,
        trials: 1,
        seed: 1,
    };
    let tr = &trials(&p).expect("trial")[0];
    let one = mvnx_document(tr.frames(60.0), 60.0);
    let head_end = one
        .find("<frame time=\"0\" index=\"0\"")
        .expect("first frame");
    let tail_start = one.rfind("</frames>").expect("end of frames");
    let frames = &one[head_end..tail_start];
    // Real MVNX frames carry more than our two fields for 23 segments: pad every frame
    // with velocity, acceleration, angular velocity and angular acceleration of 23
    // segments, which the reader must skip.
    let numbers: Vec<String> = (0..69)
        .map(|i| format!("{:.6}", (i as f64 * 0.37).sin()))
        .collect();
    let line = numbers.join(" ");
    let padding = [
        "velocity",
        "acceleration",
        "angularVelocity",
        "angularAcceleration",
    ]
    .iter()
    .map(|t| format!("<{t}>{line}</{t}>\n"))
    .collect::<String>();
    let mut text = String::from(&one[..head_end]);
    let mut index = 0usize;
    while index < 36000 {
        for (f, chunk) in frames.split_inclusive("</frame>\n").enumerate() {
            if index >= 36000 {
                break;
            }
            let chunk = chunk.replacen(&format!("index=\"{f}\""), &format!("index=\"{index}\""), 1);
            text.push_str(&chunk.replacen("</frame>", &format!("{padding}</frame>"), 1));
            index += 1;
        }
    }
    text.push_str(&one[tail_start..]);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("ten_minutes.mvnx");
    std::fs::write(&path, &text).expect("write");
    // 7 actions x 20 samples per trial, for 30 trials in the recording.
    let wanted: BTreeSet<usize> = (0..36000).step_by(13).collect();
    let mut group = c.benchmark_group("mvnx");
    group.sample_size(10);
    group.bench_function(
        format!("stream 10 min at 60 Hz ({} MB)", text.len() / 1_000_000),
        |b| {
            b.iter(|| {
                let file = std::fs::File::open(&path).expect("open");
                let rec = read_capture(
                    std::io::BufReader::with_capacity(1 << 16, file),
                    &path,
                    &wanted,
                    ArmSelection::Both,
                )
                .expect("recording");
                assert_eq!(rec.last_frame, Some(35999));
                rec
            })
        },
    );
    group.finish();
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotters backend needs system fonts, which CI machines may lack.
    config = Criterion::default().without_plots();
    targets = analysis, mvnx
}
criterion_main!(benches);
