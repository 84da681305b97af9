//! `cargo xtask slurm`: the README's Slurm array job on a real one-node Slurm cluster started
//! on this machine.
//!
//! Installs `slurm-wlm` and `munge` if missing (`setup::apt`: as root; otherwise it prints
//! the command), starts munged with a generated key and slurmctld + slurmd on localhost from a
//! minimal `slurm.conf` in `target/slurm-test` (no cgroups, state and logs there too), submits
//! the job script of `host-harness/README.md` (4 tasks instead of 32, 200 runs instead of
//! 1000, `tsd` = `target/release/tsd`, `TsdBridge.fmu` = `target/fmu/TsdBridge.fmu`), cancels
//! one task part-way with `scancel`, submits that task again (it continues from its journal),
//! merges the shards with `tsd merge` and checks the result equals the unsharded campaign
//! byte for byte. The cluster is stopped at the end, also on failure.
use crate::util::{self, root, Result};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::time::{Duration, Instant};

/// Array tasks of the test (the README's job has 32).
const TASKS: usize = 4;
/// Runs of the test grid (the README's job has 1000).
const RUNS: usize = 200;
/// The task cancelled part-way and submitted again.
const KILLED: usize = 2;

pub fn run() -> Result {
    let start = Instant::now();
    crate::setup::apt(&crate::setup::SLURM)?;
    util::cargo(&["build", "--release", "-p", "host-harness", "--bin", "tsd"])?;
    let fmu = crate::fmu::package()?;
    let target = target_dir();
    let dir = target.join("slurm-test");
    if dir.exists() {
        fs::remove_dir_all(&dir).map_err(|e| format!("cannot clear {}: {e}", dir.display()))?;
    }
    let job = dir.join("job");
    let bin = dir.join("bin");
    for d in [&job, &bin] {
        fs::create_dir_all(d).map_err(|e| format!("cannot create {}: {e}", d.display()))?;
    }
    symlink(&target.join("release/tsd"), &bin.join("tsd"))?;
    symlink(&fmu, &job.join("TsdBridge.fmu"))?;
    let script = job_script()?;
    write(&job.join("campaign.sbatch"), &script)?;

    let cluster = Cluster::start(&dir)?;
    let result = submit_kill_resume_merge(&cluster, &job, &bin, &script);
    drop(cluster);
    result?;
    eprintln!(
        "xtask slurm: merged shards = unsharded campaign, byte for byte ({:.0} s wall)",
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Where cargo puts build output: `$CARGO_TARGET_DIR` (relative to the workspace root) or
/// `<root>/target`.
fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => root().join(d),
        _ => root().join("target"),
    }
}

fn symlink(target: &Path, link: &Path) -> Result {
    std::os::unix::fs::symlink(target, link).map_err(|e| {
        format!(
            "cannot link {} -> {}: {e}",
            link.display(),
            target.display()
        )
    })
}

fn write(path: &Path, text: &str) -> Result {
    fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// The job script of host-harness/README.md's "Campaigns on a batch system", with the test's
/// task count and runs.
fn job_script() -> Result<String> {
    let readme_path = root().join("host-harness/README.md");
    let readme = fs::read_to_string(&readme_path)
        .map_err(|e| format!("cannot read {}: {e}", readme_path.display()))?;
    let section = readme
        .split("## Campaigns on a batch system")
        .nth(1)
        .ok_or("host-harness/README.md has no 'Campaigns on a batch system' section")?;
    let script = section
        .split("```bash\n")
        .nth(1)
        .and_then(|s| s.split("```").next())
        .ok_or("the batch section of host-harness/README.md has no ```bash job script")?;
    let mut script = script.to_owned();
    for (from, to) in [
        ("--array=1-32".to_owned(), format!("--array=1-{TASKS}")),
        ("/32\"".to_owned(), format!("/{TASKS}\"")),
        ("--runs 1000".to_owned(), format!("--runs {RUNS}")),
    ] {
        if !script.contains(&from) {
            return Err(format!(
                "the README's job script has no '{from}' any more: update xtask/src/slurm.rs"
            ));
        }
        script = script.replace(&from, &to);
    }
    Ok(script)
}

/// The `tsd campaign …` command of the job script as arguments, without `--shard` and
/// `--out` (the unsharded campaign), with `$SLURM_CPUS_PER_TASK` = 2.
fn unsharded_args(script: &str) -> Vec<String> {
    let joined = script.replace("\\\n", " ");
    let line = joined
        .lines()
        .find(|l| l.trim_start().starts_with("tsd campaign"))
        .unwrap_or_default();
    let mut args = Vec::new();
    let mut words = line.split_whitespace().skip(1);
    while let Some(w) = words.next() {
        match w {
            "--shard" | "--out" => {
                words.next();
            }
            _ => args.push(w.replace("\"${SLURM_CPUS_PER_TASK}\"", "2")),
        }
    }
    args
}

/// A one-node Slurm cluster (munged, slurmctld, slurmd) in `dir`; stopped when dropped.
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
    daemons: Vec<(&'static str, Child)>,
}

/// Two free TCP ports on localhost.
fn free_ports() -> Result<(u16, u16)> {
    let bind = || std::net::TcpListener::bind("127.0.0.1:0").map_err(|e| e.to_string());
    let (a, b) = (bind()?, bind()?);
    let port =
        |l: &std::net::TcpListener| l.local_addr().map(|a| a.port()).map_err(|e| e.to_string());
    Ok((port(&a)?, port(&b)?))
}

impl Cluster {
    fn start(dir: &Path) -> Result<Cluster> {
        let d = |name: &str| dir.join(name);
        for sub in ["munge", "sock", "state", "spool", "log"] {
            fs::create_dir_all(d(sub)).map_err(|e| format!("cannot create {sub}: {e}"))?;
        }
        use std::os::unix::fs::PermissionsExt;
        let mode = |p: PathBuf, m: u32| fs::set_permissions(&p, fs::Permissions::from_mode(m));
        // munged wants a private key directory and a socket directory everyone can reach.
        mode(d("munge"), 0o700).map_err(|e| e.to_string())?;
        mode(d("sock"), 0o755).map_err(|e| e.to_string())?;
        let key = d("munge/munge.key");
        util::run(
            Command::new("mungekey")
                .args(["--create", "--force", "--keyfile"])
                .arg(&key),
        )?;
        let socket = d("sock/munge.sock");
        let (ctld_port, slurmd_port) = free_ports()?;
        let cpus = 8; // more than the cores: the README's --cpus-per-task=4, two tasks at a time
        let conf = d("slurm.conf");
        let p = |name: &str| d(name).display().to_string();
        write(
            &conf,
            &format!(
                "ClusterName=tsdtest\n\
                 SlurmctldHost=localhost\n\
                 SlurmctldPort={ctld_port}\n\
                 SlurmdPort={slurmd_port}\n\
                 SlurmUser=root\n\
                 AuthType=auth/munge\n\
                 AuthInfo=socket={}\n\
                 CredType=cred/munge\n\
                 StateSaveLocation={}\n\
                 SlurmdSpoolDir={}\n\
                 SlurmctldPidFile={}\n\
                 SlurmdPidFile={}\n\
                 SlurmctldLogFile={}\n\
                 SlurmdLogFile={}\n\
                 ProctrackType=proctrack/linuxproc\n\
                 TaskPlugin=task/none\n\
                 SelectType=select/cons_tres\n\
                 SelectTypeParameters=CR_CPU\n\
                 SchedulerType=sched/builtin\n\
                 JobAcctGatherType=jobacct_gather/none\n\
                 AccountingStorageType=accounting_storage/none\n\
                 JobCompType=jobcomp/none\n\
                 MpiDefault=none\n\
                 ReturnToService=2\n\
                 SlurmdParameters=config_overrides\n\
                 NodeName=localhost CPUs={cpus} RealMemory=1000 State=UNKNOWN\n\
                 PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n",
                socket.display(),
                p("state"),
                p("spool"),
                p("slurmctld.pid"),
                p("slurmd.pid"),
                p("log/slurmctld.log"),
                p("log/slurmd.log"),
            ),
        )?;
        let mut cluster = Cluster {
            dir: dir.to_owned(),
            conf,
            daemons: Vec::new(),
        };
        let mut munged = Command::new("munged");
        munged
            .arg("--foreground")
            .arg(format!("--key-file={}", key.display()))
            .arg(format!("--socket={}", socket.display()))
            .arg(format!("--pid-file={}", p("munge/munged.pid")))
            .arg(format!("--log-file={}", p("log/munged.log")))
            .arg(format!("--seed-file={}", p("munge/seed")));
        cluster.spawn("munged", &mut munged)?;
        cluster.wait_for("munged socket", |_| socket.exists())?;
        cluster.spawn("slurmctld", Command::new("slurmctld").args(["-D", "-i"]))?;
        cluster.spawn(
            "slurmd",
            Command::new("slurmd").args(["-D", "-N", "localhost"]),
        )?;
        cluster.wait_for("the node to be idle", |c| {
            c.slurm("sinfo", &["-h", "-o", "%T"])
                .is_ok_and(|s| s.trim() == "idle")
        })?;
        eprintln!(
            "xtask slurm: cluster up ({cpus} CPUs declared on localhost, ports {ctld_port}/{slurmd_port}, {})",
            dir.display()
        );
        Ok(cluster)
    }

    fn spawn(&mut self, name: &'static str, cmd: &mut Command) -> Result {
        let log = fs::File::create(self.dir.join("log").join(format!("{name}.out")))
            .map_err(|e| e.to_string())?;
        let err = log.try_clone().map_err(|e| e.to_string())?;
        let child = cmd
            .env("SLURM_CONF", &self.conf)
            .stdout(log)
            .stderr(err)
            .spawn()
            .map_err(|e| format!("cannot start {name}: {e}"))?;
        self.daemons.push((name, child));
        Ok(())
    }

    /// Polls `ready` every 0.2 s for up to 60 s; fails naming `what` and the daemons' logs.
    fn wait_for(&mut self, what: &str, ready: impl Fn(&Cluster) -> bool) -> Result {
        let deadline = Instant::now() + Duration::from_secs(60);
        while Instant::now() < deadline {
            if ready(self) {
                return Ok(());
            }
            for (name, child) in &mut self.daemons {
                if let Ok(Some(status)) = child.try_wait() {
                    return Err(format!(
                        "{name} exited ({status}) while waiting for {what}; logs in {}",
                        self.dir.join("log").display()
                    ));
                }
            }
            std::thread::sleep(Duration::from_millis(200));
        }
        Err(format!(
            "timed out waiting for {what}; logs in {}",
            self.dir.join("log").display()
        ))
    }

    /// Runs a Slurm client command against this cluster and returns its stdout.
    fn slurm(&self, tool: &str, args: &[&str]) -> Result<String> {
        util::output(Command::new(tool).args(args).env("SLURM_CONF", &self.conf))
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = self.slurm("scancel", &["--user=root"]);
        // SIGTERM lets the daemons save their state and exit; SIGKILL if they do not.
        for (_, child) in self.daemons.iter_mut().rev() {
            let _ = Command::new("kill").arg(child.id().to_string()).status();
        }
        let deadline = Instant::now() + Duration::from_secs(15);
        for (name, child) in self.daemons.iter_mut().rev() {
            while Instant::now() < deadline && matches!(child.try_wait(), Ok(None)) {
                std::thread::sleep(Duration::from_millis(100));
            }
            if matches!(child.try_wait(), Ok(None)) {
                eprintln!("xtask slurm: {name} did not stop on SIGTERM, killing it");
                let _ = child.kill();
                let _ = child.wait();
            }
        }
        eprintln!("xtask slurm: cluster stopped");
    }
}

/// Completed records in a journal (lines after its `# end` header), 0 if absent.
fn journal_records(path: &Path) -> usize {
    fs::read_to_string(path)
        .ok()
        .and_then(|t| t.find("# end\n").map(|i| t[i + 6..].matches('\n').count()))
        .unwrap_or(0)
}

/// Waits until `squeue` lists none of `job`'s tasks.
fn wait_done(cluster: &Cluster, job: &str, timeout: Duration) -> Result {
    let deadline = Instant::now() + timeout;
    while Instant::now() < deadline {
        let q = cluster.slurm("squeue", &["-h", "-j", job, "-o", "%i %T"])?;
        if q.trim().is_empty() {
            return Ok(());
        }
        std::thread::sleep(Duration::from_millis(250));
    }
    Err(format!("job {job} still queued after {timeout:?}"))
}

fn submit_kill_resume_merge(cluster: &Cluster, job: &Path, bin: &Path, script: &str) -> Result {
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let sbatch = |extra: &[&str]| -> Result<String> {
        let out = util::output(
            Command::new("sbatch")
                .args(["--parsable", "--chdir"])
                .arg(job)
                .args(extra)
                .arg(job.join("campaign.sbatch"))
                .env("SLURM_CONF", &cluster.conf)
                .env("PATH", &path),
        )?;
        Ok(out.trim().split(';').next().unwrap_or_default().to_owned())
    };
    let t0 = Instant::now();
    let id = sbatch(&[])?;
    eprintln!("xtask slurm: submitted array job {id} ({TASKS} tasks, --runs {RUNS})");
    // Cancel task KILLED once a quarter of its units are in its journal.
    let journal = job.join(format!("shard-{KILLED}.csv.journal"));
    let units = RUNS * 9 / TASKS; // 3 speeds x 3 SNRs (both layouts per unit) x runs
    let deadline = Instant::now() + Duration::from_secs(600);
    while journal_records(&journal) < units / 4 {
        if Instant::now() > deadline || job.join(format!("shard-{KILLED}.csv")).exists() {
            return Err(format!(
                "task {KILLED} finished or stalled before it could be cancelled; see {}",
                job.display()
            ));
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let task = format!("{id}_{KILLED}");
    cluster.slurm("scancel", &[&task])?;
    wait_done(cluster, &task, Duration::from_secs(60))?;
    let kept = journal_records(&journal);
    if job.join(format!("shard-{KILLED}.csv")).exists() || kept >= units {
        return Err(format!(
            "task {KILLED} completed before scancel took effect"
        ));
    }
    eprintln!(
        "xtask slurm: cancelled task {task} after {:.1} s with {kept} of {units} units in its journal",
        t0.elapsed().as_secs_f64()
    );
    wait_done(cluster, &id, Duration::from_secs(900))?;
    let again = sbatch(&[&format!("--array={KILLED}")])?;
    wait_done(cluster, &again, Duration::from_secs(900))?;
    let log =
        fs::read_to_string(job.join(format!("slurm-{again}_{KILLED}.out"))).unwrap_or_default();
    if !log.contains("resuming from") {
        return Err(format!(
            "the resubmitted task did not resume from its journal: {log:?}"
        ));
    }
    eprintln!(
        "xtask slurm: resubmitted task {again}_{KILLED}: {}",
        log.trim()
    );
    let shards: Vec<PathBuf> = (1..=TASKS)
        .map(|k| job.join(format!("shard-{k}.csv")))
        .collect();
    for s in &shards {
        if !s.exists() {
            return Err(format!(
                "{} is missing; see the slurm-*.out logs in {}",
                s.display(),
                job.display()
            ));
        }
    }
    let tsd = bin.join("tsd");
    util::run_in(
        job,
        Command::new(&tsd)
            .arg("merge")
            .args(&shards)
            .args(["--out", "campaign.csv"]),
    )?;
    eprintln!(
        "xtask slurm: array done and merged after {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    util::run_in(
        job,
        Command::new(&tsd)
            .args(unsharded_args(script))
            .args(["--out", "unsharded.csv"]),
    )?;
    let read = |n: &str| fs::read(job.join(n)).map_err(|e| format!("cannot read {n}: {e}"));
    let (merged, whole) = (read("campaign.csv")?, read("unsharded.csv")?);
    if merged != whole {
        return Err(format!(
            "merged shards differ from the unsharded campaign ({} vs {} bytes) in {}",
            merged.len(),
            whole.len(),
            job.display()
        ));
    }
    eprintln!(
        "xtask slurm: campaign.csv = unsharded.csv ({} rows, {} bytes)",
        whole.iter().filter(|&&b| b == b'\n').count() - 1,
        whole.len()
    );
    Ok(())
}
