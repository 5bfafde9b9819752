//! Progress of a long run through `indicatif`: simulated time, steps per second, elapsed time
//! and ETA; a live bar when standard error is a terminal, plain lines otherwise (logs, CI). The
//! drivers make one on rank 0 only (the others pass `quiet`).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::time::{Duration, Instant};

/// Positions of the bar: the fraction of the simulated interval, in millionths.
const LENGTH: u64 = 1_000_000;

/// A progress reporter on standard error.
pub struct Progress {
    /// `None` when quiet.
    bar: Option<ProgressBar>,
    t0: f64,
    t_end: f64,
    step0: u64,
    /// Plain lines: the next fraction of the run that prints one, and when the last was printed.
    next_fraction: f64,
    last_line: Instant,
}

fn hms(d: Duration) -> String {
    let s = d.as_secs();
    format!("{:02}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}

impl Progress {
    /// Progress from simulated time `t0` (at step `step0`) to `t_end`; nothing at all when
    /// `quiet`.
    pub fn new(t0: f64, t_end: f64, step0: u64, quiet: bool) -> Self {
        Self::to_target(t0, t_end, step0, (!quiet).then(ProgressDrawTarget::stderr))
    }

    /// Progress drawn to `target` (a hidden one prints plain lines); `None`: quiet.
    fn to_target(t0: f64, t_end: f64, step0: u64, target: Option<ProgressDrawTarget>) -> Self {
        let bar = target.map(|target| {
            let bar = ProgressBar::with_draw_target(Some(LENGTH), target);
            let style = ProgressStyle::with_template(
                "[{bar:24}] {percent:>3}% {msg}  elapsed {elapsed_precise}  ETA {eta_precise}",
            )
            .expect("the template is valid")
            .progress_chars("#>.");
            bar.set_style(style);
            bar
        });
        Progress {
            bar,
            t0,
            t_end,
            step0,
            next_fraction: 0.1,
            last_line: Instant::now(),
        }
    }

    /// Report the state after a step: the live bar redraws itself (at most 20 times a second);
    /// plain lines come every 10 % of the run, or after 60 s without one.
    pub fn update(&mut self, t: f64, step: u64) {
        let Some(bar) = &self.bar else { return };
        let frac = ((t - self.t0) / (self.t_end - self.t0)).clamp(0.0, 1.0);
        let elapsed = bar.elapsed().as_secs_f64();
        let rate = (step - self.step0) as f64 / elapsed.max(1e-9);
        let msg = format!(
            "t = {t:.4} / {:.4}  step {step}  {rate:.0} steps/s",
            self.t_end
        );
        bar.set_position((frac * LENGTH as f64) as u64);
        if !bar.is_hidden() {
            bar.set_message(msg);
            return;
        }
        if frac < self.next_fraction && self.last_line.elapsed() < Duration::from_secs(60) {
            return;
        }
        self.last_line = Instant::now();
        while self.next_fraction <= frac {
            self.next_fraction += 0.1;
        }
        eprintln!(
            "{:3.0}% {msg}  elapsed {}  ETA {}",
            100.0 * frac,
            hms(bar.elapsed()),
            hms(bar.eta())
        );
    }

    /// End the live bar, leaving its last state on the screen.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.abandon();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quiet_has_no_bar() {
        let mut p = Progress::new(0.0, 1.0, 0, true);
        p.update(0.5, 10);
        assert!(p.bar.is_none());
    }

    #[test]
    fn plain_lines_come_every_tenth_of_the_run() {
        // a hidden target, as standard error that is not a terminal: plain lines
        let mut p = Progress::to_target(0.0, 2.0, 0, Some(ProgressDrawTarget::hidden()));
        p.update(0.05, 1);
        assert_eq!(p.next_fraction, 0.1);
        p.update(0.5, 9);
        assert!((p.next_fraction - 0.3).abs() < 1e-12, "{}", p.next_fraction);
        assert_eq!(p.bar.as_ref().unwrap().position(), LENGTH / 4);
    }

    #[test]
    fn times_print_as_hours_minutes_seconds() {
        assert_eq!(hms(Duration::from_secs(3 * 3600 + 25 * 60 + 7)), "03:25:07");
    }
}
