//! Starting a program on MPI ranks from Rust (the MPI tests, `sphdem scale`): `mpirun -n P
//! program`, with the OpenMPI settings a container or a laptop needs passed through the
//! environment (other MPI implementations ignore them).

use std::path::Path;
use std::process::Command;

/// `mpirun -n ranks program`, allowed to run as root (containers, CI) and with more ranks than
/// cores, and with `threads` rayon threads per rank.
pub fn mpirun(ranks: usize, threads: usize, program: &Path) -> Command {
    let mut command = Command::new("mpirun");
    command
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .env("OMPI_MCA_rmaps_base_oversubscribe", "1")
        .env("RAYON_NUM_THREADS", threads.to_string())
        .args(["-x", "RAYON_NUM_THREADS", "-n", &ranks.to_string()])
        .arg(program);
    command
}

/// Run `command` to completion and collect its output, killing it after `limit` (a deadlocked
/// MPI job must fail a test, not hang it).
pub fn output_within(
    command: &mut Command,
    limit: std::time::Duration,
) -> std::io::Result<std::process::Output> {
    use std::io::Read;
    use std::process::Stdio;
    let mut child = command
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()?;
    // drain both pipes while waiting, so a talkative child never blocks on a full pipe
    let drain = |pipe: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            if let Some(mut p) = pipe {
                let _ = p.read_to_end(&mut bytes);
            }
            bytes
        })
    };
    let stdout = drain(child.stdout.take().map(|p| Box::new(p) as _));
    let stderr = drain(child.stderr.take().map(|p| Box::new(p) as _));
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break status;
        }
        if start.elapsed() > limit {
            child.kill()?;
            child.wait()?;
            let err = stderr.join().unwrap_or_default();
            return Err(std::io::Error::new(
                std::io::ErrorKind::TimedOut,
                format!("killed after {limit:?}: {}", String::from_utf8_lossy(&err)),
            ));
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    Ok(std::process::Output {
        status,
        stdout: stdout.join().unwrap_or_default(),
        stderr: stderr.join().unwrap_or_default(),
    })
}

/// Run `command` within `limit` and return its output if it succeeded; otherwise one message
/// naming the command, how it ended and what it printed on standard error.
pub fn succeed(
    command: &mut Command,
    limit: std::time::Duration,
) -> Result<std::process::Output, String> {
    let out = output_within(command, limit).map_err(|e| format!("{command:?}: {e}"))?;
    if out.status.success() {
        Ok(out)
    } else {
        Err(format!(
            "{command:?} failed ({}):\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}
