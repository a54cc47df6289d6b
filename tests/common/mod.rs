//! Helpers shared by the integration tests that compare sweep summaries.

/// The rows of a `summary.csv` text without its wall-clock columns (`wall_time_s`,
/// `realtime_factor`): what two sweeps of the same file must agree on, run for run.
pub fn deterministic_rows(summary_csv: &str) -> Vec<Vec<String>> {
    let mut reader = csv::Reader::from_reader(summary_csv.as_bytes());
    let header = reader.headers().unwrap().clone();
    reader
        .records()
        .map(|r| {
            r.unwrap()
                .iter()
                .zip(header.iter())
                .filter(|(_, h)| *h != "wall_time_s" && *h != "realtime_factor")
                .map(|(v, _)| v.to_string())
                .collect()
        })
        .collect()
}
