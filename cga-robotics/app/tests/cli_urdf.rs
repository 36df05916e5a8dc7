//! `cga-arm` on real robot descriptions: `--lock`, `--lock-others`, `links`, and the
//! scenario's `robot` table with `lock` / `lock_others`.

use cga_robotics::scenario::{RobotSpec, ScenarioConfig};
use std::path::PathBuf;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cga-arm"))
        .args(args)
        .output()
        .expect("run cga-arm")
}

fn robot(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data/robots")
        .join(name)
        .display()
        .to_string()
}

fn states_file(n: usize) -> tempfile_path::Path {
    let q: Vec<String> = (0..n).map(|k| format!("{}", 0.1 * k as f64)).collect();
    tempfile_path::write(&format!("[{{\"q\": [{}]}}]", q.join(", ")))
}

/// A temporary file removed on drop (no dependency).
mod tempfile_path {
    pub struct Path(pub std::path::PathBuf);
    impl Drop for Path {
        fn drop(&mut self) {
            let _ = std::fs::remove_file(&self.0);
        }
    }
    pub fn write(text: &str) -> Path {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!(
            "cga-arm-cli-urdf-{}-{}.json",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::write(&p, text).unwrap();
        Path(p)
    }
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn eval_with_lock_others_and_with_explicit_locks_agree() {
    let urdf = robot("panda_hand.urdf");
    let states = states_file(7);
    let s = states.0.to_str().unwrap();
    let base = [
        "eval",
        "--urdf",
        &urdf,
        "--tool",
        "panda_hand_tcp",
        "--states",
        s,
    ];

    let refused = run(&base);
    assert_eq!(refused.status.code(), Some(2));
    let msg = stderr(&refused);
    assert!(
        msg.contains("--lock panda_finger_joint") && msg.contains("--lock-others"),
        "{msg}"
    );

    let others = run(&[&base[..], &["--lock-others"]].concat());
    assert!(others.status.success(), "{}", stderr(&others));
    let explicit = run(&[
        &base[..],
        &[
            "--lock",
            "panda_finger_joint1=0",
            "--lock",
            "panda_finger_joint2=0",
        ],
    ]
    .concat());
    assert!(explicit.status.success(), "{}", stderr(&explicit));
    assert_eq!(stdout(&others), stdout(&explicit));
    let v: serde_json::Value = serde_json::from_str(&stdout(&others)).unwrap();
    assert_eq!(v["states"][0]["mass_matrix"].as_array().unwrap().len(), 7);

    // a different finger opening moves the hand's centre of mass
    let open = run(&[
        &base[..],
        &["--lock-others", "--lock", "panda_finger_joint1=0.04"],
    ]
    .concat());
    assert!(open.status.success(), "{}", stderr(&open));
    assert_ne!(stdout(&open), stdout(&others));
}

#[test]
fn bad_lock_flags_are_refused() {
    let urdf = robot("panda_hand.urdf");
    let states = states_file(7);
    let s = states.0.to_str().unwrap();
    for (flag, words) in [
        ("finger", "NAME=VALUE"),
        ("panda_finger_joint1=x", "not a number"),
        ("panda_finger_joint1=nan", "not a finite number"),
        ("=1", "no joint name"),
    ] {
        let o = run(&[
            "eval",
            "--urdf",
            &urdf,
            "--tool",
            "panda_hand_tcp",
            "--states",
            s,
            "--lock",
            flag,
        ]);
        assert_eq!(o.status.code(), Some(2), "{flag}");
        assert!(stderr(&o).contains(words), "{flag}: {}", stderr(&o));
    }
    let o = run(&[
        "eval",
        "--urdf",
        &urdf,
        "--tool",
        "panda_hand_tcp",
        "--states",
        s,
        "--lock",
        "ghost=0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("locked joint `ghost` is not in the URDF"),
        "{}",
        stderr(&o)
    );
    let o = run(&["eval", "--paper-arm", "--states", s, "--lock-others"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not --paper-arm"), "{}", stderr(&o));
    let o = run(&[
        "simulate",
        "--lock-others",
        "--duration",
        "0.01",
        "--no-figures",
        "--out",
        "/nonexistent/x",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("need a URDF robot"), "{}", stderr(&o));
}

#[test]
fn mimic_robot_evaluates_with_one_coordinate_fewer() {
    let states = states_file(5);
    let o = run(&[
        "eval",
        "--urdf",
        &robot("ur5_mimic.urdf"),
        "--tool",
        "tool0",
        "--states",
        states.0.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["states"][0]["mass_matrix"].as_array().unwrap().len(), 5);
    assert_eq!(v["states"][0]["joint_axes"].as_array().unwrap().len(), 6);
}

#[test]
fn links_prints_the_tree_with_joint_types_and_leaves() {
    let o = run(&["links", "--urdf", &robot("panda_hand.urdf")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("panda_hand_tcp"), "{out}");
    assert!(
        out.contains("(prismatic joint `panda_finger_joint2`, mimics `panda_finger_joint1`)"),
        "{out}"
    );
    assert!(out.contains("(revolute joint `panda_joint1`)"), "{out}");
    let leaf = out
        .lines()
        .find(|l| l.contains("panda_leftfinger"))
        .unwrap();
    assert!(leaf.ends_with("[leaf]"), "{out}");
    let inner = out
        .lines()
        .find(|l| l.trim_start().starts_with("panda_link3"))
        .unwrap();
    assert!(!inner.ends_with("[leaf]"), "{out}");
    assert!(out.contains("leaves"), "{out}");
    let o = run(&["links", "--urdf", "/nonexistent.urdf"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn scenario_robot_table_takes_lock_and_lock_others() {
    let toml = format!(
        "robot = {{ urdf = \"{}\", tool = \"panda_hand_tcp\", lock = {{ panda_finger_joint1 = 0.01 }}, lock_others = true }}\n",
        robot("panda_hand.urdf")
    );
    let c = ScenarioConfig::from_toml_str(&toml).unwrap();
    match &c.robot {
        RobotSpec::Urdf {
            lock, lock_others, ..
        } => {
            assert_eq!(lock["panda_finger_joint1"], 0.01);
            assert!(*lock_others);
        }
        other => panic!("{other:?}"),
    }
    let o = c.robot.urdf_options();
    assert!(o.lock_others);
    assert_eq!(o.locked_joints["panda_finger_joint1"], 0.01);
    // the effective configuration repeats them
    let again = ScenarioConfig::from_toml_str(&c.to_toml_string().unwrap()).unwrap();
    assert_eq!(again.robot, c.robot);
    let bad = toml.replace("lock_others", "lock_other");
    assert!(ScenarioConfig::from_toml_str(&bad).is_err());
}

#[test]
fn simulate_with_lock_others_runs_and_records_it() {
    let dir = std::env::temp_dir().join(format!("cga-arm-cli-urdf-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let config = dir.join("panda.toml");
    std::fs::write(
        &config,
        format!(
            "robot = {{ urdf = \"{}\", tool = \"panda_hand_tcp\" }}\nduration = 0.02\n\
             controller = \"computed-torque\"\n[reference]\ncenter = [40.0, 0.0, 40.0]\n\
             cos_amplitude = [0.0, 0.0, 0.0]\nsin_amplitude = [0.0, 0.0, 0.0]\n\
             direction = [0.0, 0.0, -1.0]\n",
            robot("panda_hand.urdf")
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let (c, o) = (config.to_str().unwrap(), out.to_str().unwrap());
    let refused = run(&["simulate", "--config", c, "--no-figures", "--out", o]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        stderr(&refused).contains("--lock-others"),
        "{}",
        stderr(&refused)
    );
    let ran = run(&[
        "simulate",
        "--config",
        c,
        "--no-figures",
        "--out",
        o,
        "--lock-others",
    ]);
    assert!(ran.status.success(), "{}", stderr(&ran));
    let effective = std::fs::read_to_string(out.join("config.toml")).unwrap();
    assert!(effective.contains("lock_others = true"), "{effective}");
    // the effective configuration repeats the run without the flag
    let again = run(&[
        "simulate",
        "--config",
        out.join("config.toml").to_str().unwrap(),
        "--no-figures",
        "--out",
        dir.join("again").to_str().unwrap(),
    ]);
    assert!(again.status.success(), "{}", stderr(&again));
    let _ = std::fs::remove_dir_all(&dir);
}
