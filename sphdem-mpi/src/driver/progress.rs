//! Progress of a long run: simulated time, steps per second and ETA; a live bar on a terminal,
//! plain lines otherwise (logs, CI).

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// A progress reporter on standard error.
pub struct Progress {
    start: Instant,
    last: Instant,
    t0: f64,
    t_end: f64,
    step0: u64,
    tty: bool,
    quiet: bool,
    next_fraction: f64,
}

fn hms(secs: f64) -> String {
    let s = secs.max(0.0).round() as u64;
    format!("{:02}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}

impl Progress {
    /// Progress from simulated time `t0` (at step `step0`) to `t_end`.
    pub fn new(t0: f64, t_end: f64, step0: u64, quiet: bool) -> Self {
        let now = Instant::now();
        Progress {
            start: now,
            last: now,
            t0,
            t_end,
            step0,
            tty: std::io::stderr().is_terminal(),
            quiet,
            next_fraction: 0.1,
        }
    }

    /// Report the state after a step, at most every 0.2 s on a terminal and every 10 % of the
    /// run (or 60 s) otherwise.
    pub fn update(&mut self, t: f64, step: u64) {
        if self.quiet {
            return;
        }
        let now = Instant::now();
        let frac = ((t - self.t0) / (self.t_end - self.t0)).clamp(0.0, 1.0);
        let due = if self.tty {
            now - self.last > Duration::from_millis(200)
        } else {
            frac >= self.next_fraction || now - self.last > Duration::from_secs(60)
        };
        if !due {
            return;
        }
        self.last = now;
        while self.next_fraction <= frac {
            self.next_fraction += 0.1;
        }
        let elapsed = (now - self.start).as_secs_f64();
        let rate = (step - self.step0) as f64 / elapsed.max(1e-9);
        let eta = if frac > 0.0 {
            elapsed * (1.0 - frac) / frac
        } else {
            f64::NAN
        };
        let line = format!(
            "t = {t:.4} / {:.4}  step {step}  {rate:.0} steps/s  elapsed {}  ETA {}",
            self.t_end,
            hms(elapsed),
            hms(eta)
        );
        let mut err = std::io::stderr().lock();
        if self.tty {
            let width = 24;
            let filled = (frac * width as f64) as usize;
            let _ = write!(
                err,
                "\r[{}{}] {:3.0}% {line}\x1b[K",
                "#".repeat(filled),
                ".".repeat(width - filled),
                frac * 100.0
            );
        } else {
            let _ = writeln!(err, "{:3.0}% {line}", frac * 100.0);
        }
    }

    /// End the live line.
    pub fn finish(&self) {
        if self.tty && !self.quiet {
            eprintln!();
        }
    }
}
