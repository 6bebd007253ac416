//! Tests of `wsm_core::outputs` on synthetic campaign results (10 × 10 grid, every status):
//! archives, logs (REBA columns included, older files without them), the suitability and
//! REBA maps, curves and plots.

use std::path::PathBuf;

use wsm_core::outputs::{self, MapLayout, RgbImage};
use wsm_core::results::{CampaignResults, CurvePoint, EvaluationRecord, MorphologyResult, Status};

const N: usize = 10;

fn tmp_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("outputs")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn status_of(i: usize, j: usize) -> Status {
    if i == 9 && j < 2 {
        Status::NotEvaluated
    } else if i <= 1 && j >= 8 {
        Status::Terminated
    } else if j >= 7 {
        Status::Inaccurate
    } else {
        Status::Suitable
    }
}

fn synthetic() -> CampaignResults {
    let heights: Vec<f64> = (0..N).map(|i| 1.5 + 0.05 * i as f64).collect();
    let bmis: Vec<f64> = (0..N).map(|j| 18.0 + 2.0 * j as f64).collect();
    let parameter_names: Vec<String> = [
        "K_p",
        "w_p_leg",
        "w_p_torso",
        "K_c",
        "x_com_ref",
        "w_tau_min",
        "dx_ft",
        "dy_ft",
        "x_root",
        "y_root",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let parameter_ranges = vec![
        [250.0, 2500.0],
        [1.0, 100.0],
        [1.0, 100.0],
        [1e3, 1e4],
        [-0.5, 0.8],
        [0.1, 10.0],
        [-0.4, 0.4],
        [0.1, 0.6],
        [-0.4, 0.4],
        [0.1, 0.6],
    ];
    let mut morphologies = Vec::new();
    for (i, &h) in heights.iter().enumerate() {
        for (j, &bmi) in bmis.iter().enumerate() {
            let status = status_of(i, j);
            let f_ergo = 0.1 + 0.013 * i as f64 + 0.021 * j as f64;
            let f_perf = 0.05 + 0.1 * (j as f64 - 6.0) + 0.01 * i as f64;
            let f_suit = match status {
                Status::Suitable => f_ergo,
                Status::Inaccurate => 1000.0 + f_perf,
                _ => 2000.0,
            };
            let frac = ((i * 7 + j * 3) % 11) as f64 / 10.0;
            let parameters = parameter_ranges
                .iter()
                .map(|[lo, hi]| lo + frac * (hi - lo))
                .collect();
            morphologies.push(MorphologyResult {
                height_m: h,
                bmi,
                sex: wsm_core::dhm::Sex::Male,
                weight: Some(1.0 / (N * N) as f64),
                status,
                f_suit,
                record: EvaluationRecord {
                    f_perf: Some(f_perf),
                    f_ergo: Some(f_ergo),
                    eps_p: Some(0.01 + 0.003 * j as f64),
                    eps_r: Some(1.0 + 0.7 * i as f64),
                    termination: (status == Status::Terminated).then(|| "fall".to_string()),
                    simulated: Some(10.0 - 0.1 * i as f64),
                    belt_contact_time: Some(0.01 * j as f64),
                    belt_peak_force: Some(3.0 * i as f64),
                    reba_peak: Some((1 + (i + j) % 15) as f64),
                    reba_mean: Some(1.0 + 0.25 * ((i + j) % 15) as f64),
                    reba_continuous_peak: Some(1.5 + 0.9 * ((i * 3 + j) % 15) as f64),
                    reba_continuous_mean: Some(1.0 + 0.1 * (i + j) as f64),
                },
                parameters,
                found_at: (i * N + j + 1) as u64 * 37,
                label: (status != Status::Suitable).then_some(wsm_core::labels::Label::Open),
                why: (status != Status::Suitable).then(|| format!("cell {i} {j}: open")),
                settled_at: (status == Status::Suitable).then_some((i + j) as u64 * 11),
            });
        }
    }
    let curve = (0..20)
        .map(|k| CurvePoint {
            evaluations: 100 * (k + 1),
            fail_rate: 0.9 * (-(k as f64) / 6.0).exp(),
            mean_f_suit: 1500.0 * (-(k as f64) / 3.0).exp() + 0.2,
        })
        .collect();
    CampaignResults {
        scenario: "Scenario-A".into(),
        algorithm: "MTME".into(),
        heights,
        bmis,
        morphologies,
        grids: Vec::new(),
        workforce: None,
        parameter_names,
        parameter_ranges,
        curve,
    }
}

fn png_size(path: &std::path::Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |k: usize| u32::from_be_bytes(bytes[k..k + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
fn archive_csv_parses_back_to_the_input() {
    let r = synthetic();
    let path = tmp_dir("csv").join("archive.csv");
    outputs::write_archive_csv(&r, &path).unwrap();
    let mut reader = csv::Reader::from_path(&path).unwrap();
    let mut expected: Vec<String> = ["height_m", "bmi", "sex", "weight", "status", "f_suit"]
        .iter()
        .chain(EvaluationRecord::COLUMNS)
        .map(|s| s.to_string())
        .collect();
    expected.extend(r.parameter_names.iter().cloned());
    expected.extend(["found_at", "settled_at", "label", "why"].map(String::from));
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, expected);
    assert_eq!(header.len(), 6 + 12 + 10 + 2 + 2);
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 100);
    let at = |name: &str| header.iter().position(|c| c == name).unwrap();
    for (row, m) in rows.iter().zip(&r.morphologies) {
        let f = |k: usize| row[k].parse::<f64>().unwrap();
        assert_eq!([f(0), f(1)], [m.height_m, m.bmi]);
        assert_eq!((&row[2], Some(f(3))), ("male", m.weight));
        assert_eq!(&row[4], m.status.as_str());
        assert_eq!(f(5), m.f_suit);
        let back = EvaluationRecord::from_cells(|c| row.get(at(c))).unwrap();
        assert_eq!(back, m.record);
        assert_eq!(
            &row[at("termination")],
            m.record.termination.as_deref().unwrap_or("")
        );
        let params: Vec<f64> = (18..28).map(f).collect();
        assert_eq!(params, m.parameters);
        assert_eq!(row[28].parse::<u64>().unwrap(), m.found_at);
        let settled = m.settled_at.map(|n| n.to_string()).unwrap_or_default();
        assert_eq!(row[29], settled);
        assert_eq!(&row[30], m.label.map_or("", |l| l.as_str()));
        assert_eq!(&row[31], m.why.as_deref().unwrap_or(""));
    }
    // A measure not measured is an empty cell.
    let mut r = r;
    r.morphologies[0].record.reba_peak = None;
    r.morphologies[0].record.reba_continuous_mean = None;
    outputs::write_archive_csv(&r, &path).unwrap();
    let mut reader = csv::Reader::from_path(&path).unwrap();
    let row = reader.records().next().unwrap().unwrap();
    assert_eq!(
        (&row[at("reba_peak")], &row[at("reba_continuous_mean")]),
        ("", "")
    );
    assert_eq!(
        row[at("reba_mean")].parse::<f64>().ok(),
        r.morphologies[0].record.reba_mean
    );
    assert!(
        !path.with_file_name(".archive.csv.tmp").exists(),
        "temporary file left"
    );
}

#[test]
fn archive_json_round_trips() {
    let r = synthetic();
    let path = tmp_dir("json").join("archive.json");
    outputs::write_archive_json(&r, &path).unwrap();
    assert_eq!(outputs::read_archive_json(&path).unwrap(), r);
}

#[test]
fn archive_json_writes_a_measure_not_measured_as_null_and_reads_older_archives() {
    let r = synthetic();
    let dir = tmp_dir("json_reba");
    let path = dir.join("archive.json");
    // Not measured is written as null and read back as not measured.
    let mut none = r.clone();
    none.morphologies[7].record.reba_peak = None;
    outputs::write_archive_json(&none, &path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("\"reba_peak\": null"));
    assert_eq!(outputs::read_archive_json(&path).unwrap(), none);
    // The record's keys sit flat in each morphology, in record order, between f_suit and
    // the parameters (their places in the text: a parsed `Value` sorts its keys).
    let first = &text[text.find("\"morphologies\"").unwrap()..];
    let at = |k: &str| first.find(&format!("\"{k}\":")).unwrap();
    let places: Vec<usize> = std::iter::once("f_suit")
        .chain(EvaluationRecord::COLUMNS.iter().copied())
        .chain(["parameters"])
        .map(at)
        .collect();
    assert!(places.is_sorted(), "{places:?}");
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    // label and why only on a cell that is not suitable.
    let labelled = if r.morphologies[0].label.is_some() {
        2
    } else {
        0
    };
    let settled = usize::from(r.morphologies[0].settled_at.is_some());
    assert_eq!(
        json["morphologies"][0].as_object().unwrap().len(),
        20 + labelled + settled,
        "height_m, bmi, sex, weight, status, f_suit, the 12 measures, parameters, found_at \
         (label, why and settled_at when set)"
    );
    // An archive.json written before REBA, the simulated time and the labels were kept
    // (no such keys) reads, those not measured, everything else as written.
    let mut json = json;
    for m in json["morphologies"].as_array_mut().unwrap() {
        let m = m.as_object_mut().unwrap();
        m.retain(|k, _| {
            !k.starts_with("reba_")
                && !["simulated", "label", "why", "settled_at"].contains(&k.as_str())
        });
        assert_eq!(m.len(), 15);
    }
    std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    let old = outputs::read_archive_json(&path).unwrap();
    for (a, b) in old.morphologies.iter().zip(&r.morphologies) {
        let measured = EvaluationRecord {
            simulated: None,
            reba_peak: None,
            reba_mean: None,
            reba_continuous_peak: None,
            reba_continuous_mean: None,
            ..b.record.clone()
        };
        assert_eq!(a.record, measured);
        assert_eq!(a.settled_at, None);
        assert_eq!(
            (a.f_suit, a.found_at, &a.parameters),
            (b.f_suit, b.found_at, &b.parameters)
        );
    }
    // Deserialised directly (serde defaults), a morphology without the keys is None too.
    let m: MorphologyResult = serde_json::from_value(json["morphologies"][0].clone()).unwrap();
    assert!(m.record.reba_peak.is_none() && m.record.simulated.is_none());
}

/// An evaluation row of the synthetic log.
fn eval_row(k: u64) -> outputs::EvaluationRow {
    let fell = k.is_multiple_of(3);
    outputs::EvaluationRow {
        evaluation: k,
        batch: k / 4,
        task: (k % 4) as usize,
        height_m: 1.6 + 0.01 * k as f64,
        bmi: 22.0,
        status: if fell {
            Status::Terminated
        } else {
            Status::Suitable
        },
        f_suit: 0.1 * k as f64,
        record: EvaluationRecord {
            f_perf: (!fell).then_some(0.0),
            f_ergo: Some(0.2),
            eps_p: Some(0.01),
            eps_r: Some(1.5),
            termination: fell.then(|| "fall".to_string()),
            simulated: Some(10.0),
            belt_contact_time: Some(0.0),
            belt_peak_force: Some(0.0),
            reba_peak: (!fell).then_some(7.0),
            reba_mean: Some(5.25 + 0.001 * k as f64),
            reba_continuous_peak: Some(7.5),
            reba_continuous_mean: Some(6.125),
        },
        error: (k == 5).then(|| "a panic, with a comma".to_string()),
        parameters: (0..10).map(|p| p as f64 + 0.5 * k as f64).collect(),
    }
}

/// `rows` in the layout of a binary from before REBA was computed: the measures of that
/// time, `NaN` for not measured.
fn pre_reba_log(rows: &[outputs::EvaluationRow], names: &[String]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut h: Vec<&str> = vec![
        "evaluation",
        "batch",
        "task",
        "height_m",
        "bmi",
        "status",
        "f_suit",
        "f_perf",
        "f_ergo",
        "eps_p",
        "eps_r",
        "termination",
        "simulated",
        "belt_contact_time",
        "belt_peak_force",
        "error",
    ];
    h.extend(names.iter().map(String::as_str));
    w.write_record(&h).unwrap();
    let nan = |x: Option<f64>| x.map_or("NaN".to_string(), |x| x.to_string());
    for r in rows {
        let m = &r.record;
        let mut c = vec![
            r.evaluation.to_string(),
            r.batch.to_string(),
            r.task.to_string(),
            r.height_m.to_string(),
            r.bmi.to_string(),
            r.status.as_str().to_string(),
            r.f_suit.to_string(),
        ];
        c.extend([m.f_perf, m.f_ergo, m.eps_p, m.eps_r].map(nan));
        c.push(m.termination.clone().unwrap_or_default());
        c.extend([m.simulated, m.belt_contact_time, m.belt_peak_force].map(nan));
        c.push(r.error.clone().unwrap_or_default());
        c.extend(r.parameters.iter().map(f64::to_string));
        w.write_record(&c).unwrap();
    }
    String::from_utf8(w.into_inner().unwrap()).unwrap()
}

#[test]
fn evaluations_csv_reads_by_column_name_and_rewrites_older_logs() {
    let dir = tmp_dir("evaluations");
    let names: Vec<String> = (0..10).map(|p| format!("p{p}")).collect();
    let path = dir.join("evaluations.csv");
    let rows: Vec<_> = (1..=6).map(eval_row).collect();
    outputs::append_evaluations(&path, &names, &rows[..3]).unwrap();
    outputs::append_evaluations(&path, &names, &rows[3..]).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let header = text.lines().next().unwrap();
    assert_eq!(header, outputs::evaluation_header(&names).join(","));
    assert!(
        header.contains(",f_suit,f_perf,")
            && header.ends_with(",error,p0,p1,p2,p3,p4,p5,p6,p7,p8,p9")
    );
    assert_eq!(outputs::read_evaluations_csv(&path).unwrap(), rows);
    // Not measured is an empty cell: row 3 fell (no f_perf, no REBA peak).
    let third: Vec<&str> = text.lines().nth(3).unwrap().split(',').collect();
    assert_eq!((third[7], third[15]), ("", ""), "{third:?}");
    // A log as the binary before REBA wrote it (no REBA, `NaN` for not measured).
    let old = pre_reba_log(&rows, &names);
    std::fs::write(&path, &old).unwrap();
    let back = outputs::read_evaluations_csv(&path).unwrap();
    let without_reba = |r: &outputs::EvaluationRow| {
        let mut r = r.clone();
        r.record = EvaluationRecord {
            reba_peak: None,
            reba_mean: None,
            reba_continuous_peak: None,
            reba_continuous_mean: None,
            ..r.record
        };
        r
    };
    assert_eq!(back, rows.iter().map(without_reba).collect::<Vec<_>>());
    // Resuming into it (cut back to the checkpoint, then appended): the file is rewritten
    // in today's layout, the old rows read as before, the new rows carry their REBA.
    outputs::truncate_evaluations(&path, 4).unwrap();
    outputs::append_evaluations(&path, &names, &rows[4..]).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.lines().next().unwrap(), header);
    let back = outputs::read_evaluations_csv(&path).unwrap();
    assert_eq!(back.len(), 6);
    assert_eq!(
        back[..4],
        rows[..4].iter().map(without_reba).collect::<Vec<_>>()[..]
    );
    assert_eq!(back[4..], rows[4..]);
    // A log of other parameters is not appended to.
    let other: Vec<String> = (0..10).map(|p| format!("q{p}")).collect();
    assert!(outputs::append_evaluations(&path, &other, &rows[..1]).is_err());
}

#[test]
fn archive_json_reads_non_finite_values_as_not_measured() {
    let mut r = synthetic();
    r.morphologies[3].record.f_perf = Some(f64::NAN);
    r.morphologies[4].f_suit = f64::INFINITY;
    let path = tmp_dir("json_nan").join("archive.json");
    outputs::write_archive_json(&r, &path).unwrap();
    let back = outputs::read_archive_json(&path).unwrap();
    assert!(back.morphologies[3].record.f_perf.is_none());
    assert!(back.morphologies[4].f_suit.is_nan());
    assert_eq!(back.morphologies[5], r.morphologies[5]);
}

#[test]
fn log_csv_has_one_column_per_field() {
    let stats = wsm_core::mtme::ArchiveStats {
        filled: 40,
        fill_ratio: 0.4,
        fail_rate: 0.75,
        mean_cost: Some(812.5),
        median_cost: None,
        p5_cost: Some(0.125),
        p95_cost: Some(2000.0),
    };
    let rows = vec![
        wsm_core::mtme::LogRow {
            batch: 0,
            evaluations: 64,
            batch_evaluations: 64,
            improvements: 40,
            errors: 1,
            t_size: None,
            stats,
        },
        wsm_core::mtme::LogRow {
            batch: 1,
            evaluations: 128,
            batch_evaluations: 64,
            improvements: 3,
            errors: 0,
            t_size: Some(5),
            stats,
        },
    ];
    let path = tmp_dir("log").join("log.csv");
    outputs::write_log_csv(&rows, &path).unwrap();
    let mut reader = csv::Reader::from_path(&path).unwrap();
    assert_eq!(
        reader.headers().unwrap().iter().collect::<Vec<_>>(),
        [
            "batch",
            "evaluations",
            "batch_evaluations",
            "improvements",
            "errors",
            "t_size",
            "filled",
            "fill_ratio",
            "fail_rate",
            "mean_cost",
            "median_cost",
            "p5_cost",
            "p95_cost"
        ]
    );
    let recs: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(recs.len(), 2);
    assert_eq!(
        recs[1].iter().collect::<Vec<_>>(),
        [
            "1", "128", "64", "3", "0", "5", "40", "0.4", "0.75", "812.5", "", "0.125", "2000"
        ]
    );
    assert_eq!(&recs[0][5], "");
    // ... and reads back to the same rows.
    assert_eq!(outputs::read_log_csv(&path).unwrap(), rows);
}

#[derive(Debug, PartialEq, Eq, Clone, Copy)]
enum Class {
    Red,
    Green,
    Grey,
    Other,
}

fn classify([r, g, b]: [u8; 3]) -> Class {
    let (r, g, b) = (r as i32, g as i32, b as i32);
    if r > g + 40 && r > b + 40 {
        Class::Red
    } else if g > r + 20 && g > b + 20 {
        Class::Green
    } else if (r - g).abs() < 10 && (g - b).abs() < 10 && (120..220).contains(&r) {
        Class::Grey
    } else {
        Class::Other
    }
}

/// The class of most pixels of a 9 × 9 patch around `(x, y)`, and how many of its pixels
/// are dark red.
fn patch_class(img: &RgbImage, (x, y): (i32, i32)) -> (Class, usize) {
    let mut counts = [0usize; 4];
    let mut dark_red = 0;
    for dy in -4..=4 {
        for dx in -4..=4 {
            let p = img.pixel((x + dx) as u32, (y + dy) as u32);
            let class = classify(p);
            dark_red += usize::from(class == Class::Red && p[0] < 170);
            counts[class as usize] += 1;
        }
    }
    let (k, &n) = counts.iter().enumerate().max_by_key(|(_, n)| **n).unwrap();
    assert!(n > 40, "no majority colour at ({x}, {y}): {counts:?}");
    let class = [Class::Red, Class::Green, Class::Grey, Class::Other][k];
    (class, dark_red)
}

#[test]
fn suitability_map_png_and_svg() {
    let r = synthetic();
    let dir = tmp_dir("map");
    let (png, svg) = (dir.join("map.png"), dir.join("map.svg"));
    outputs::suitability_map(&r, &png, &svg).unwrap();
    assert_eq!(png_size(&png), outputs::MAP_SIZE);

    let img = outputs::render_suitability_map(&r).unwrap();
    assert_eq!((img.width, img.height), outputs::MAP_SIZE);
    let layout: MapLayout = outputs::map_layout(&r);
    for i in 0..N {
        for j in 0..N {
            let (x, y) = layout.cell_center(i, j);
            let (class, _) = patch_class(&img, (x, y));
            let expected = match status_of(i, j) {
                Status::Suitable => Class::Green,
                Status::Inaccurate | Status::Terminated => Class::Red,
                Status::NotEvaluated => Class::Grey,
            };
            assert_eq!(class, expected, "cell ({i}, {j})");
            // Below the × marker of terminated cells: dark red (hatched) there only.
            let below = (x, y + (0.3 * layout.cell_height()) as i32);
            let (_, dark_red) = patch_class(&img, below);
            let terminated = status_of(i, j) == Status::Terminated;
            assert_eq!(
                terminated,
                dark_red > 60,
                "cell ({i}, {j}): {dark_red} dark red pixels"
            );
        }
    }
    // The most accurate inaccurate cell is lighter than the least accurate one.
    let light = img.pixel_at(layout.cell_center(2, 7));
    let strong = img.pixel_at(layout.cell_center(9, 9));
    assert!(light[1] > strong[1], "{light:?} vs {strong:?}");

    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "{}", &text[..60.min(text.len())]);
    assert!(text.trim_end().ends_with("</svg>"));
    assert!(text.contains("<text"));
    assert!(text.contains("Suitability map — Scenario-A · MTME"));
    assert!(text.contains("30 / 100 cannot do the job (2 not evaluated)"));
}

#[test]
fn reba_map_colours_each_cell_by_its_action_level() {
    use outputs::RebaLevel;
    let mut r = synthetic();
    // One cell without a REBA value although it has an elite (an older archive).
    r.morphologies[55].record.reba_peak = None;
    let dir = tmp_dir("reba_map");
    let png = dir.join("reba_map.png");
    outputs::reba_map(&r, &png).unwrap();
    assert_eq!(png_size(&png), outputs::REBA_MAP_SIZE);
    assert_eq!(outputs::REBA_MAP_SIZE, outputs::MAP_SIZE);
    let img = outputs::render_reba_map(&r).unwrap();
    // The same cells as the suitability map.
    let layout = outputs::reba_map_layout(N, N);
    assert_eq!(layout, outputs::map_layout(&r));
    let colour = |l: RebaLevel| -> [u8; 3] {
        match l {
            RebaLevel::Negligible => [26, 150, 65],
            RebaLevel::Low => [166, 217, 106],
            RebaLevel::Medium => [254, 224, 110],
            RebaLevel::High => [253, 141, 60],
            RebaLevel::VeryHigh => [215, 25, 28],
        }
    };
    let mut seen = std::collections::HashSet::new();
    for i in 0..N {
        for j in 0..N {
            let m = &r.morphologies[i * N + j];
            let (x, y) = layout.cell_center(i, j);
            // Below the label, right of the M_p− dot.
            let below = (x + 8, y + (0.3 * layout.cell_height()) as i32);
            let level = if m.status == Status::NotEvaluated {
                None
            } else {
                outputs::reba_level(wsm_core::results::nan(m.record.reba_peak))
            };
            let want = level.map_or([175, 175, 175], colour);
            assert_eq!(img.pixel_at(below), want, "cell ({i}, {j}): {level:?}");
            if let Some(l) = level {
                seen.insert(l);
                // The label: pixels of another colour around the centre.
                let mut ink = 0;
                for dy in -6..=6 {
                    for dx in -10..=10 {
                        ink += usize::from(img.pixel_at((x + dx, y + dy)) != want);
                    }
                }
                assert!(ink > 10, "cell ({i}, {j}) has no label ({ink} px)");
            }
            // M_p− elites carry a black dot near the top-left corner.
            let ((l, t), _) = layout.cell_rect(i, j);
            let mut dark = 0;
            for dy in 0..20 {
                for dx in 0..20 {
                    let p = img.pixel_at((l + dx, t + dy));
                    dark += usize::from(p.iter().all(|&c| c < 40));
                }
            }
            let failing = matches!(m.status, Status::Inaccurate | Status::Terminated);
            assert_eq!(dark > 5, failing, "cell ({i}, {j}): {dark} dark px");
        }
    }
    assert_eq!(seen.len(), 5, "every level appears: {seen:?}");
    // Several panels side by side (one per sex, say) in one image.
    let values: Vec<f64> = r
        .morphologies
        .iter()
        .map(|m| wsm_core::results::nan(m.record.reba_peak))
        .collect();
    let panel = outputs::RebaPanel {
        title: "panel",
        heights: &r.heights,
        bmis: &r.bmis,
        values: &values,
        marked: &[],
    };
    let two = dir.join("two.png");
    outputs::reba_map_panels(&[panel, panel], &two).unwrap();
    assert_eq!(
        png_size(&two),
        (2 * outputs::REBA_MAP_SIZE.0, outputs::REBA_MAP_SIZE.1)
    );
    let short = outputs::RebaPanel {
        values: &values[..10],
        ..panel
    };
    assert!(outputs::reba_map_panels(&[short], &two).is_err());
    // The action levels of the scores.
    let level = |s: f64| outputs::reba_level(s).map(RebaLevel::name);
    assert_eq!(level(1.0), Some("negligible"));
    assert_eq!((level(2.0), level(3.0)), (Some("low"), Some("low")));
    assert_eq!((level(4.0), level(7.0)), (Some("medium"), Some("medium")));
    assert_eq!((level(8.0), level(10.0)), (Some("high"), Some("high")));
    assert_eq!(
        (level(11.0), level(15.0)),
        (Some("very high"), Some("very high"))
    );
    assert_eq!((level(3.2), level(f64::NAN)), (Some("medium"), None));
}

trait PixelAt {
    fn pixel_at(&self, p: (i32, i32)) -> [u8; 3];
}

impl PixelAt for RgbImage {
    fn pixel_at(&self, (x, y): (i32, i32)) -> [u8; 3] {
        self.pixel(x as u32, y as u32)
    }
}

#[test]
fn marching_squares_on_a_linear_field() {
    let (nrows, ncols) = (5, 7);
    let field: Vec<f64> = (0..nrows * ncols)
        .map(|k| (k % ncols) as f64 + (k / ncols) as f64)
        .collect();
    for level in [0.5, 3.3, 4.0, 9.75] {
        let segments = outputs::marching_squares(&field, nrows, ncols, level);
        assert!(!segments.is_empty(), "level {level}");
        for [a, b] in &segments {
            for (x, y) in [a, b] {
                assert!(
                    (x + y - level).abs() < 1e-12,
                    "({x}, {y}) off the {level} line"
                );
                assert!((0.0..=(ncols - 1) as f64).contains(x));
                assert!((0.0..=(nrows - 1) as f64).contains(y));
            }
            assert!((a.0 - b.0).hypot(a.1 - b.1) > 1e-9, "degenerate segment");
        }
        // The pieces cover the whole line x + y = level inside the grid.
        let length: f64 = segments
            .iter()
            .map(|[a, b]| (a.0 - b.0).hypot(a.1 - b.1))
            .sum();
        let x_lo = (level - (nrows - 1) as f64).max(0.0);
        let x_hi = level.min((ncols - 1) as f64);
        assert!(
            (length - (x_hi - x_lo) * 2f64.sqrt()).abs() < 1e-9,
            "level {level}: {length}"
        );
    }
    assert!(outputs::marching_squares(&field, nrows, ncols, 100.0).is_empty());
}

#[test]
fn marching_squares_skips_undefined_cells() {
    let mut field = vec![0.0, 1.0, 2.0, 1.0, 2.0, 3.0];
    field[2] = f64::NAN;
    // Only the left square (all finite) is contoured.
    let segments = outputs::marching_squares(&field, 2, 3, 1.5);
    assert_eq!(segments.len(), 1);
    for (x, y) in segments[0] {
        assert!(x <= 1.0 && (x + y - 1.5).abs() < 1e-12);
    }
}

#[test]
fn percentiles_interpolate_like_numpy() {
    let v = [4.0, 1.0, 3.0, 2.0, f64::NAN];
    assert_eq!(outputs::percentile(&v, 0.0), Some(1.0));
    assert_eq!(outputs::percentile(&v, 50.0), Some(2.5));
    assert_eq!(outputs::percentile(&v, 20.0), Some(1.6));
    assert_eq!(outputs::percentile(&[], 50.0), None);
}

#[test]
fn compare_counts_flips_and_failures() {
    let a = synthetic();
    let mut b = a.clone();
    b.algorithm = "CMA-all".into();
    // Three flips: two M_p+ → M_p−, one M_p− → M_p+; NotEvaluated changes never count.
    for (k, status) in [
        (3 * N + 2, Status::Inaccurate),
        (5 * N + 4, Status::Terminated),
        (6 * N + 8, Status::Suitable),
    ] {
        b.morphologies[k].status = status;
    }
    b.morphologies[9 * N].status = Status::Inaccurate;
    let dir = tmp_dir("compare");
    let summary = outputs::compare(&a, &b, &dir).unwrap();
    assert!(
        summary.contains("A: Scenario-A · MTME: 30 / 100 cannot do the job"),
        "{summary}"
    );
    assert!(
        summary.contains("B: Scenario-A · CMA-all: 32 / 100 cannot do the job"),
        "{summary}"
    );
    assert!(
        summary.contains("flipping between M_p+ and M_p−: 3 (M_p+ → M_p−: 2, M_p− → M_p+: 1)"),
        "{summary}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("summary.txt")).unwrap(),
        summary
    );
    assert_eq!(png_size(&dir.join("compare_maps.png")), (2000, 800));
    assert_eq!(png_size(&dir.join("difference.png")), outputs::MAP_SIZE);
}

#[test]
fn compare_rejects_different_grids() {
    let a = synthetic();
    let mut b = a.clone();
    b.bmis[3] += 1.0;
    assert!(outputs::compare_summary(&a, &b).is_err());
}

#[test]
fn other_plots_are_written() {
    let r = synthetic();
    let dir = tmp_dir("plots");
    outputs::parameter_maps(&r, &dir.join("parameters.png")).unwrap();
    outputs::parameter_distributions(&r, &dir.join("distributions.png")).unwrap();
    assert_eq!(png_size(&dir.join("parameters.png")), (1500, 710));
    // Runs sampled at different evaluation counts.
    let shifted: Vec<CurvePoint> = r
        .curve
        .iter()
        .map(|p| CurvePoint {
            evaluations: p.evaluations + 37,
            fail_rate: p.fail_rate * 0.8,
            ..*p
        })
        .collect();
    let curves = vec![
        ("MTME".to_string(), vec![r.curve.clone(), shifted]),
        ("random".to_string(), vec![r.curve[..12].to_vec()]),
    ];
    outputs::fail_rate_plot(&curves, &dir.join("fail_rate.png")).unwrap();
    assert_eq!(png_size(&dir.join("fail_rate.png")), (1000, 800));
}

#[test]
fn time_series_plots_are_written() {
    let n = 300;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.04).collect();
    let series = wsm_core::activity::series::TimeSeries {
        back_flexion: t.iter().map(|x| 20.0 * (x * 0.8).sin()).collect(),
        com_margin: t.iter().map(|x| 0.1 - 0.01 * x).collect(),
        lumbar: t.iter().map(|x| [0.3 * x.sin(), 0.1, -0.05 * x]).collect(),
        joint_effort: t
            .iter()
            .map(|x| {
                (0..20)
                    .map(|j| ((x + j as f64) * 0.3).sin().abs())
                    .collect()
            })
            .collect(),
        tracking_error: t.iter().map(|x| 0.02 * (-x).exp()).collect(),
        joint_names: (0..20).map(|j| format!("joint_{j}")).collect(),
        t,
        ..Default::default()
    };
    let dir = tmp_dir("series");
    let files = outputs::time_series_plots(&series, &dir).unwrap();
    assert_eq!(files.len(), 5);
    for f in files {
        let (w, _) = png_size(&f);
        assert_eq!(w, 1000);
    }
    // An empty series still gives (empty) plots rather than an error or a panic.
    outputs::time_series_plots(&Default::default(), &tmp_dir("series_empty")).unwrap();
}

#[test]
fn fonts_register_once_from_many_threads_and_need_no_system_fonts() {
    let r = synthetic();
    let handles: Vec<_> = (0..4)
        .map(|_| {
            let r = r.clone();
            std::thread::spawn(move || {
                outputs::ensure_fonts().unwrap();
                outputs::render_suitability_map(&r).unwrap()
            })
        })
        .collect();
    let images: Vec<RgbImage> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert!(images.windows(2).all(|w| w[0] == w[1]), "renders differ");
    // Text was drawn (dark pixels in the title band) with the embedded font, and neither
    // fontconfig nor freetype is loaded into the process.
    let dark = (0..outputs::MAP_SIZE.0)
        .flat_map(|x| (10..40).map(move |y| (x, y)))
        .filter(|&(x, y)| images[0].pixel(x, y).iter().all(|c| *c < 80))
        .count();
    assert!(dark > 200, "title not drawn: {dark} dark pixels");
    #[cfg(target_os = "linux")]
    {
        let maps = std::fs::read_to_string("/proc/self/maps").unwrap();
        assert!(!maps.contains("fontconfig") && !maps.contains("freetype"));
    }
}
