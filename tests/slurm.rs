//! A real Slurm on this machine: the test starts its own munged, slurmctld and slurmd (one node,
//! config, key, state and logs in a temporary folder, ports of its own), submits the arena
//! benchmark through `assets/slurm/submit.sh` as a 4-task job array plus the merge job, waits
//! with bounded timeouts, and checks that the merged files are byte for byte an unsharded run's.
//! The daemons are stopped by their PIDs however the test ends (a guard's `Drop`).
//!
//! Needs Debian's `slurm-wlm` and `munge` (installed by `.ci/test`) and root (`SlurmdUser=root`);
//! without them it fails and says so.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const TOOLS: [&str; 8] = [
    "munged",
    "mungekey",
    "slurmctld",
    "slurmd",
    "sbatch",
    "scontrol",
    "sinfo",
    "scancel",
];

/// The full path of a Slurm or munge program, looked up on PATH and in the sbin folders (which a
/// non-login shell may leave off PATH).
fn tool(name: &str) -> PathBuf {
    let path = std::env::var("PATH").unwrap_or_default();
    let found = path
        .split(':')
        .chain(["/usr/sbin", "/sbin", "/usr/bin"])
        .map(|dir| Path::new(dir).join(name))
        .find(|p| p.is_file());
    found.unwrap_or_else(|| {
        panic!(
            "Slurm is not installed: no `{name}` on PATH or in /usr/sbin. Install it with \
             `apt-get install -y slurm-wlm munge` (bash .ci/test does)"
        )
    })
}

/// The daemons and jobs of one test cluster; dropping it cancels the jobs and stops the daemons.
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
    daemons: Vec<(&'static str, Child)>,
}

impl Cluster {
    fn start(dir: &Path) -> Cluster {
        let mut cluster = Cluster {
            dir: dir.to_path_buf(),
            conf: dir.join("slurm.conf"),
            daemons: Vec::new(),
        };
        let socket = cluster.start_munge();
        fs::write(&cluster.conf, slurm_conf(dir, &socket)).unwrap();
        for state in ["state", "spool"] {
            fs::create_dir_all(dir.join(state)).unwrap();
        }
        cluster.spawn("slurmctld", &["-D", "-i"]);
        cluster.spawn("slurmd", &["-D"]);
        cluster.wait_until("the node is idle", Duration::from_secs(60), |c| {
            let state = c.run("sinfo", &["-h", "-o", "%t"]);
            String::from_utf8_lossy(&state.stdout).trim() == "idle"
        });
        cluster
    }

    /// A munged with a key and socket of its own, so nothing of the machine's is used or changed.
    fn start_munge(&mut self) -> PathBuf {
        let key_dir = self.dir.join("munge-key");
        let run_dir = self.dir.join("munge");
        fs::create_dir_all(&key_dir).unwrap();
        fs::create_dir_all(&run_dir).unwrap();
        set_mode(&key_dir, 0o700);
        set_mode(&run_dir, 0o755);
        let key = key_dir.join("munge.key");
        let made = Command::new(tool("mungekey"))
            .arg("--create")
            .arg(format!("--keyfile={}", key.display()))
            .output()
            .unwrap();
        assert!(made.status.success(), "mungekey: {}", text(&made.stderr));
        let socket = run_dir.join("munge.socket");
        let file = |name: &str| format!("{}", run_dir.join(name).display());
        self.spawn(
            "munged",
            &[
                "--foreground",
                "--force",
                &format!("--socket={}", socket.display()),
                &format!("--key-file={}", key.display()),
                &format!("--log-file={}", file("munged.log")),
                &format!("--pid-file={}", file("munged.pid")),
                &format!("--seed-file={}", file("munged.seed")),
            ],
        );
        self.wait_until("munged's socket", Duration::from_secs(20), |_| {
            socket.exists()
        });
        socket
    }

    fn spawn(&mut self, name: &'static str, args: &[&str]) {
        let log = fs::File::create(self.dir.join(format!("{name}.out"))).unwrap();
        let child = Command::new(tool(name))
            .args(args)
            .env("SLURM_CONF", &self.conf)
            .stdin(Stdio::null())
            .stdout(log.try_clone().unwrap())
            .stderr(log)
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {name}: {e}"));
        self.daemons.push((name, child));
    }

    /// A Slurm client command against this cluster, in its folder.
    fn run(&self, name: &str, args: &[&str]) -> Output {
        Command::new(tool(name))
            .args(args)
            .env("SLURM_CONF", &self.conf)
            .current_dir(&self.dir)
            .output()
            .unwrap()
    }

    /// Polls `ready` twice a second; past `limit`, fails with the daemons' logs.
    fn wait_until(&mut self, what: &str, limit: Duration, mut ready: impl FnMut(&Self) -> bool) {
        let started = Instant::now();
        while !ready(self) {
            for (name, child) in &mut self.daemons {
                if let Ok(Some(status)) = child.try_wait() {
                    panic!(
                        "{name} exited ({status}) waiting for {what}\n{}",
                        self_logs(&self.dir)
                    );
                }
            }
            assert!(
                started.elapsed() < limit,
                "no {what} after {limit:?}\n{}",
                self_logs(&self.dir)
            );
            std::thread::sleep(Duration::from_millis(500));
        }
    }

    /// `JobState=` and `Reason=` of every line `scontrol show job` gives for `job` (one per
    /// array task).
    fn job_states(&self, job: &str) -> Vec<(String, String)> {
        let out = self.run("scontrol", &["show", "job", "-o", job]);
        let field = |line: &str, key: &str| {
            line.split_whitespace()
                .find_map(|w| w.strip_prefix(key))
                .unwrap_or("")
                .to_string()
        };
        text(&out.stdout)
            .lines()
            .map(|l| (field(l, "JobState="), field(l, "Reason=")))
            .collect()
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        // Jobs first (slurmstepd outlives slurmd), then the daemons, newest first, by PID.
        let _ = self.run("scancel", &["--user", "root"]);
        while let Some((_, mut child)) = self.daemons.pop() {
            let _ = Command::new("kill")
                .args(["-TERM", &child.id().to_string()])
                .status();
            let deadline = Instant::now() + Duration::from_secs(10);
            while matches!(child.try_wait(), Ok(None)) && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(100));
            }
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

fn set_mode(path: &Path, mode: u32) {
    use std::os::unix::fs::PermissionsExt;
    fs::set_permissions(path, fs::Permissions::from_mode(mode)).unwrap();
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The end of every log in the folder: what a failed wait shows.
fn self_logs(dir: &Path) -> String {
    let mut out = String::new();
    let mut logs: Vec<PathBuf> = fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "out" || x == "log"))
        .collect();
    logs.sort();
    for log in logs {
        let body = fs::read_to_string(&log).unwrap_or_default();
        let tail: Vec<&str> = body.lines().rev().take(15).collect();
        out += &format!("--- {}\n", log.display());
        for line in tail.into_iter().rev() {
            out += line;
            out.push('\n');
        }
    }
    out
}

/// A port nobody listens on now (the OS's pick), for a daemon of ours.
fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn short_hostname() -> String {
    let out = Command::new("hostname").arg("-s").output().unwrap();
    text(&out.stdout).trim().to_string()
}

/// One node (this machine, by its short name, reached at 127.0.0.1 so no name lookup is needed)
/// in one partition, everything Slurm keeps under `dir`, and the munge socket of this test.
fn slurm_conf(dir: &Path, munge_socket: &Path) -> String {
    let host = short_hostname();
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    let meminfo = fs::read_to_string("/proc/meminfo").unwrap();
    let total_kib: u64 = meminfo
        .lines()
        .find_map(|l| l.strip_prefix("MemTotal:"))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .expect("MemTotal in /proc/meminfo");
    let memory_mib = (total_kib / 1024).saturating_sub(1024).max(256);
    let d = dir.display();
    format!(
        "ClusterName=vortextest\nSlurmctldHost={host}(127.0.0.1)\nSlurmctldPort={}\nSlurmdPort={}\n\
         AuthType=auth/munge\nAuthInfo=socket={}\nCredType=cred/munge\nMpiDefault=none\n\
         ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nSlurmUser=root\n\
         SlurmdUser=root\nStateSaveLocation={d}/state\nSlurmdSpoolDir={d}/spool\n\
         SlurmctldPidFile={d}/slurmctld.pid\nSlurmdPidFile={d}/slurmd.pid\n\
         SlurmctldLogFile={d}/slurmctld.log\nSlurmdLogFile={d}/slurmd.log\n\
         SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\nReturnToService=2\n\
         NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={memory_mib} State=UNKNOWN\n\
         PartitionName=main Nodes={host} Default=YES MaxTime=INFINITE State=UP\n",
        free_port(),
        free_port(),
        munge_socket.display()
    )
}

fn arena() -> (String, String) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/maps/movingai_arena");
    let name = |f: &str| dir.join(f).display().to_string();
    (name("arena.map"), name("arena.map.scen"))
}

/// Submits the arena study through the project's script; the array's and the merge's job ids.
fn submit(cluster: &Cluster) -> (String, String) {
    let (map, scen) = arena();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/slurm/submit.sh");
    let out = Command::new("bash")
        .arg(script)
        .args(["4", "shards", "merged", "movingai", &map, &scen])
        .env("SLURM_CONF", &cluster.conf)
        .env("VORTEX_APF", env!("CARGO_BIN_EXE_vortex-apf"))
        .current_dir(&cluster.dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "submit.sh: {}", text(&out.stderr));
    let ids: Vec<String> = text(&out.stdout).lines().map(str::to_string).collect();
    assert_eq!(ids.len(), 2, "submit.sh prints two job ids: {ids:?}");
    (ids[0].clone(), ids[1].clone())
}

/// Waits for the merge job to finish; fails at once if it cannot run (a task failed).
fn wait_for_merge(cluster: &mut Cluster, merge: &str) {
    let merge = merge.to_string();
    cluster.wait_until("finished merge job", Duration::from_secs(180), |c| {
        let states = c.job_states(&merge);
        let (state, reason) = states.first().cloned().unwrap_or_default();
        assert!(
            ![
                "FAILED",
                "CANCELLED",
                "TIMEOUT",
                "NODE_FAIL",
                "OUT_OF_MEMORY"
            ]
            .contains(&state.as_str())
                && reason != "DependencyNeverSatisfied",
            "merge job {merge}: {state} ({reason})\n{}",
            self_logs(&c.dir)
        );
        state == "COMPLETED"
    });
}

#[test]
fn the_arena_benchmark_as_a_slurm_array_merges_into_the_unsharded_files() {
    for name in TOOLS {
        tool(name);
    }
    let uid = fs::read_to_string("/proc/self/status").unwrap();
    assert!(
        uid.lines()
            .any(|l| l.starts_with("Uid:") && l.split_whitespace().nth(1) == Some("0")),
        "the Slurm test runs slurmd as root (SlurmdUser=root): run it as root, as CI does"
    );
    let dir = std::env::temp_dir().join(format!("vortex-apf-slurm-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();

    let mut cluster = Cluster::start(&dir);
    let (array, merge) = submit(&cluster);
    wait_for_merge(&mut cluster, &merge);
    let tasks = cluster.job_states(&array);
    assert_eq!(tasks.len(), 4, "four array tasks: {tasks:?}");
    assert!(tasks.iter().all(|(s, _)| s == "COMPLETED"), "{tasks:?}");
    drop(cluster);

    let mut shards: Vec<String> = fs::read_dir(dir.join("shards"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    shards.sort();
    assert_eq!(
        shards,
        (0..4)
            .map(|k| format!("shard-{k}-of-4.json"))
            .collect::<Vec<_>>()
    );

    let (map, scen) = arena();
    let whole = dir.join("whole");
    let out = Command::new(env!("CARGO_BIN_EXE_vortex-apf"))
        .args(["movingai", &map, &scen, "--out-dir"])
        .arg(&whole)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    for name in ["runs.csv", "summary.md", "success.png"] {
        let a = fs::read(whole.join(name)).unwrap();
        let b = fs::read(dir.join("merged").join(name))
            .unwrap_or_else(|e| panic!("merged {name}: {e}\n{}", self_logs(&dir)));
        assert!(a == b, "the merged {name} differs from the unsharded run's");
    }
    let _ = fs::remove_dir_all(&dir);
}
