//! MCAP recordings (src/recording): written files are read back with a minimal MCAP parser
//! (uncompressed chunks, as foxglove writes them without compression features), and the
//! protobuf messages decoded with foxglove's own message types.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use foxglove::Decode;
use foxglove::messages::{FrameTransforms, JointStates, SceneUpdate};
use wsm_core::recording::{self, RecordingError, analysis::AnalysisMessage, demo};

// ------------------------------------------------------------------------------------------
// Minimal MCAP reader (https://mcap.dev/spec).

struct Channel {
    topic: String,
    encoding: String,
    schema_name: String,
    schema_encoding: String,
}

#[derive(Default)]
struct Mcap {
    channels: BTreeMap<u16, Channel>,
    /// (channel id, log time, data), in file order.
    messages: Vec<(u16, u64, Vec<u8>)>,
    /// Statistics record: total message count and per-channel counts.
    stats: Option<(u64, BTreeMap<u16, u64>)>,
}

struct Cursor<'a>(&'a [u8]);

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> &'a [u8] {
        let (a, b) = self.0.split_at(n);
        self.0 = b;
        a
    }
    fn u16(&mut self) -> u16 {
        u16::from_le_bytes(self.take(2).try_into().unwrap())
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take(4).try_into().unwrap())
    }
    fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.take(8).try_into().unwrap())
    }
    fn bytes32(&mut self) -> &'a [u8] {
        let n = self.u32() as usize;
        self.take(n)
    }
    fn string(&mut self) -> String {
        String::from_utf8(self.bytes32().to_vec()).unwrap()
    }
}

const MAGIC: &[u8] = b"\x89MCAP0\r\n";

fn read_mcap(path: &Path) -> Mcap {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.starts_with(MAGIC) && bytes.ends_with(MAGIC),
        "MCAP magic"
    );
    let mut out = Mcap::default();
    let mut schemas = BTreeMap::new();
    let mut footer = false;
    read_records(
        &bytes[8..bytes.len() - 8],
        &mut out,
        &mut schemas,
        &mut footer,
    );
    assert!(footer, "no footer record");
    out
}

fn read_records(
    mut data: &[u8],
    out: &mut Mcap,
    schemas: &mut BTreeMap<u16, (String, String)>,
    footer: &mut bool,
) {
    while !data.is_empty() {
        let mut c = Cursor(data);
        let op = c.take(1)[0];
        let len = c.u64() as usize;
        let mut r = Cursor(c.take(len));
        data = c.0;
        match op {
            0x02 => *footer = true,
            0x03 => {
                let id = r.u16();
                let name = r.string();
                schemas.insert(id, (name, r.string()));
            }
            0x04 => {
                let id = r.u16();
                let schema = r.u16();
                let topic = r.string();
                let encoding = r.string();
                let (schema_name, schema_encoding) = schemas[&schema].clone();
                let ch = Channel {
                    topic,
                    encoding,
                    schema_name,
                    schema_encoding,
                };
                out.channels.insert(id, ch);
            }
            0x05 => {
                let ch = r.u16();
                let _sequence = r.u32();
                let log_time = r.u64();
                let publish_time = r.u64();
                assert_eq!(log_time, publish_time);
                out.messages.push((ch, log_time, r.0.to_vec()));
            }
            0x06 => {
                let (_start, _end, size, _crc) = (r.u64(), r.u64(), r.u64(), r.u32());
                assert_eq!(r.string(), "", "chunks are uncompressed");
                let n = r.u64() as usize;
                let records = r.take(n);
                assert_eq!(records.len() as u64, size);
                read_records(records, out, schemas, footer);
            }
            0x0B => {
                let count = r.u64();
                let (_schemas, _channels) = (r.u16(), r.u32());
                let (_att, _meta, _chunks) = (r.u32(), r.u32(), r.u32());
                let (_start, _end) = (r.u64(), r.u64());
                let mut m = Cursor(r.bytes32());
                let mut per = BTreeMap::new();
                while !m.0.is_empty() {
                    per.insert(m.u16(), m.u64());
                }
                out.stats = Some((count, per));
            }
            _ => {}
        }
    }
}

impl Mcap {
    fn topic_messages(&self, topic: &str) -> Vec<(u64, &[u8])> {
        let id = self
            .channels
            .iter()
            .find(|(_, c)| c.topic == topic)
            .map(|(i, _)| *i);
        let id = id.unwrap_or_else(|| panic!("no channel {topic}"));
        self.messages
            .iter()
            .filter(|m| m.0 == id)
            .map(|m| (m.1, &m.2[..]))
            .collect()
    }
}

// ------------------------------------------------------------------------------------------

fn human() -> dhm::Model {
    dhm::build_human(&dhm::Morphology::new(1.75, 24.0, dhm::Sex::Male).unwrap()).unwrap()
}

fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("recording")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const N: usize = 50;

fn write_demo(
    dir: &Path,
    with_tool: bool,
) -> (dhm::Model, wsm_core::activity::TimeSeries, PathBuf) {
    let m = human();
    let s = demo::demo_series(&m, N as f64 / 50.0, 50.0);
    assert_eq!(s.t.len(), N);
    let path = dir.join("demo.mcap");
    let tool = demo::demo_tool();
    let tool = with_tool.then_some(&tool);
    recording::write_mcap(&path, &m, &demo::demo_world(), tool, &s).unwrap();
    (m, s, path)
}

#[test]
fn channels_counts_and_timestamps() {
    let (_, s, path) = write_demo(&out_dir("channels"), true);
    let f = read_mcap(&path);
    let set: BTreeMap<&str, (&str, &str, &str)> = f
        .channels
        .values()
        .map(|c| {
            let v = (
                c.encoding.as_str(),
                c.schema_name.as_str(),
                c.schema_encoding.as_str(),
            );
            (c.topic.as_str(), v)
        })
        .collect();
    let expected = BTreeMap::from([
        ("/tf", ("protobuf", "foxglove.FrameTransforms", "protobuf")),
        ("/scene", ("protobuf", "foxglove.SceneUpdate", "protobuf")),
        (
            "/joint_states",
            ("protobuf", "foxglove.JointStates", "protobuf"),
        ),
        ("/analysis", ("json", "wsm.Analysis", "jsonschema")),
    ]);
    assert_eq!(set, expected);
    let t_ns: Vec<u64> = s.t.iter().map(|t| (t * 1e9).round() as u64).collect();
    for topic in ["/tf", "/joint_states", "/analysis"] {
        let times: Vec<u64> = f.topic_messages(topic).iter().map(|m| m.0).collect();
        assert_eq!(
            times, t_ns,
            "{topic}: one message per sample at the sample time"
        );
        assert!(times.windows(2).all(|w| w[0] < w[1]));
    }
    assert_eq!(
        f.topic_messages("/scene")
            .iter()
            .map(|m| m.0)
            .collect::<Vec<_>>(),
        [0]
    );
    let (total, per) = f.stats.expect("a statistics record");
    assert_eq!(total as usize, 3 * N + 1);
    assert_eq!(per.values().sum::<u64>(), total);
}

#[test]
fn messages_decode_and_match_the_series() {
    let (m, s, path) = write_demo(&out_dir("decode"), true);
    let f = read_mcap(&path);
    // /tf: world → every body, com, tool; the right hand moves.
    let tf: Vec<FrameTransforms> = f
        .topic_messages("/tf")
        .iter()
        .map(|(_, d)| FrameTransforms::decode(*d).unwrap())
        .collect();
    let children: BTreeSet<&str> = tf[0]
        .transforms
        .iter()
        .map(|t| t.child_frame_id.as_str())
        .collect();
    let mut want: BTreeSet<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
    want.extend(["com", "tool"]);
    assert_eq!(children, want);
    assert!(
        tf[0]
            .transforms
            .iter()
            .all(|t| t.parent_frame_id == "world")
    );
    let hand = |k: usize| {
        let t = tf[k]
            .transforms
            .iter()
            .find(|t| t.child_frame_id == "right_hand")
            .unwrap();
        let v = t.translation.unwrap();
        nalgebra::Vector3::new(v.x, v.y, v.z)
    };
    let b = s.body_names.iter().position(|n| n == "right_hand").unwrap();
    assert!((hand(N / 2) - s.body_poses[N / 2][b].translation.vector).norm() < 1e-12);
    assert!((hand(N / 2) - hand(0)).norm() > 0.3, "the right hand moves");
    // /scene: frame-locked body entities on frames that /tf publishes, boxes in world.
    let (_, d) = f.topic_messages("/scene")[0];
    let scene = SceneUpdate::decode(d).unwrap();
    assert_eq!(scene.entities.len(), m.bodies.len() + 3 + 2);
    for e in &scene.entities {
        assert!(
            e.frame_id == "world" || children.contains(e.frame_id.as_str()),
            "{}",
            e.id
        );
        assert!(e.frame_locked);
    }
    let arm = scene
        .entities
        .iter()
        .find(|e| e.id == "body/right_upper_arm")
        .unwrap();
    assert!(!arm.cylinders.is_empty() && arm.spheres.len() >= 2 * arm.cylinders.len());
    // /joint_states: q and τ of every DoF.
    let js = JointStates::decode(f.topic_messages("/joint_states")[N / 2].1).unwrap();
    assert_eq!(js.joints.len(), m.dofs.len());
    for (k, j) in js.joints.iter().enumerate() {
        assert_eq!(j.name, m.dofs[k].name);
        assert_eq!(j.position, Some(s.q[N / 2][7 + k]));
        assert_eq!(j.effort, Some(s.tau[N / 2][k]));
    }
    // /analysis: JSON matching the series.
    let a: AnalysisMessage =
        serde_json::from_slice(f.topic_messages("/analysis")[N / 2].1).unwrap();
    assert_eq!(a, recording::analysis::sample(&s, N / 2));
    assert_eq!(a.joint_effort.len(), m.joints.len());
    assert!(
        a.back_flexion_deg > 5.0,
        "the demo bends forward: {}",
        a.back_flexion_deg
    );
}

#[test]
fn without_a_tool_there_is_no_tool_frame_nor_entity() {
    let (m, _, path) = write_demo(&out_dir("no_tool"), false);
    let f = read_mcap(&path);
    let tf = FrameTransforms::decode(f.topic_messages("/tf")[0].1).unwrap();
    assert_eq!(tf.transforms.len(), m.bodies.len() + 1);
    let scene = SceneUpdate::decode(f.topic_messages("/scene")[0].1).unwrap();
    assert!(scene.entities.iter().all(|e| e.id != "tool"));
}

#[test]
fn an_inconsistent_series_is_rejected_and_writes_nothing() {
    let dir = out_dir("invalid");
    let m = human();
    let good = demo::demo_series(&m, 0.1, 100.0);
    let path = dir.join("bad.mcap");
    let mut cases = Vec::new();
    let mut s = good.clone();
    s.tau.pop();
    cases.push(s);
    let mut s = good.clone();
    s.body_poses[3].pop();
    cases.push(s);
    let mut s = good.clone();
    s.t[5] = s.t[2];
    cases.push(s);
    let mut s = good.clone();
    s.body_names.retain(|n| n != "head");
    cases.push(s);
    cases.push(wsm_core::activity::TimeSeries::default());
    for s in &cases {
        let r = recording::write_mcap(&path, &m, &[], None, s);
        assert!(matches!(r, Err(RecordingError::InvalidSeries(_))), "{r:?}");
    }
    let mut s = good.clone();
    s.tool_pose.clear();
    let r = recording::write_mcap(&path, &m, &[], Some(&demo::demo_tool()), &s);
    assert!(matches!(r, Err(RecordingError::InvalidSeries(_))));
    let bad_tool = recording::ToolGeometry {
        radius: 0.02,
        tip_offset: [0.0; 3],
    };
    let r = recording::write_mcap(&path, &m, &[], Some(&bad_tool), &good);
    assert!(matches!(r, Err(RecordingError::InvalidTool(_))));
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "nothing written"
    );
}

#[test]
fn rewriting_replaces_the_file_atomically() {
    let dir = out_dir("atomic");
    let (m, s, path) = write_demo(&dir, true);
    let short = demo::demo_series(&m, 0.2, 50.0);
    recording::write_mcap(&path, &m, &[], None, &short).unwrap();
    assert_eq!(read_mcap(&path).topic_messages("/tf").len(), short.t.len());
    assert_ne!(short.t.len(), s.t.len());
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["demo.mcap"], "no temporary file left");
    // A missing directory is created; a device is refused (not replaced by a file).
    recording::write_mcap(&dir.join("missing/x.mcap"), &m, &[], None, &short).unwrap();
    assert!(dir.join("missing/x.mcap").is_file());
    let r = recording::write_mcap(std::path::Path::new("/dev/null"), &m, &[], None, &short);
    assert!(matches!(r, Err(RecordingError::Io { .. })));
}

#[test]
fn ten_seconds_at_100_hz_size_and_write_time() {
    let dir = out_dir("size");
    let m = human();
    let s = demo::demo_series(&m, 10.0, 100.0);
    let path = dir.join("10s.mcap");
    let t0 = std::time::Instant::now();
    recording::write_mcap(&path, &m, &demo::demo_world(), Some(&demo::demo_tool()), &s).unwrap();
    let dt = t0.elapsed();
    let size = std::fs::metadata(&path).unwrap().len();
    println!(
        "10 s at 100 Hz: {} samples, {:.2} MB, written in {:.0} ms",
        s.t.len(),
        size as f64 / 1e6,
        dt.as_secs_f64() * 1e3
    );
    assert_eq!(read_mcap(&path).topic_messages("/tf").len(), 1000);
    assert!(dt.as_secs_f64() < 10.0);
}
