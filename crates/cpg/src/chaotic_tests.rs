//! The chaotic CPG against the plain-Python reference of
//! `tests/unit/cpg_reference.py` (trajectories in `fixtures/chaotic.txt`, written
//! by `python scripts/cpg_fixtures.py`), against the outcome table of
//! `docs/algorithms/cpg.md`, and its accessors and errors.

use crate::chaotic::{
    check_period, lock_index, map, measured_period, ChaoticCpg, ControlConfig, MAX_PERIOD,
    MIN_PERIOD,
};

struct Case {
    name: String,
    period: Option<u32>,
    rate: f64,
    mu_max: f64,
    supervise: bool,
    budget: u32,
    q: usize,
    head: Vec<[f64; 2]>,
    orbit: Vec<[f64; 2]>,
}

fn fixture() -> (usize, Vec<Case>) {
    let text = include_str!("fixtures/chaotic.txt");
    let mut lines = text.lines();
    let first: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
    let (steps, head): (usize, usize) = (first[1].parse().unwrap(), first[3].parse().unwrap());
    let pair = |l: &str| -> [f64; 2] {
        let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
        [v[0], v[1]]
    };
    let mut cases = Vec::new();
    while let Some(h) = lines.next() {
        let f: Vec<&str> = h.split_whitespace().collect();
        assert_eq!(f[0], "case");
        let q: usize = f[7].parse().unwrap();
        let rows: Vec<[f64; 2]> = (&mut lines).take(head + q).map(pair).collect();
        cases.push(Case {
            name: f[1].into(),
            period: (f[2] != "none").then(|| f[2].parse().unwrap()),
            rate: f[3].parse().unwrap(),
            mu_max: f[4].parse().unwrap(),
            supervise: f[5] == "1",
            budget: f[6].parse().unwrap(),
            q,
            head: rows[..head].to_vec(),
            orbit: rows[head..].to_vec(),
        });
    }
    (steps, cases)
}

/// One period rotated to start at its largest o1 (so orbits compare at any phase).
fn canonical(orbit: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let k = (0..orbit.len())
        .max_by(|&a, &b| orbit[a][0].total_cmp(&orbit[b][0]))
        .unwrap();
    orbit[k..].iter().chain(&orbit[..k]).copied().collect()
}

fn run(cpg: &mut ChaoticCpg, n: usize) -> Vec<[f64; 2]> {
    (0..n).map(|_| cpg.step()).collect()
}

#[test]
fn trajectories_match_the_python_reference() {
    let (steps, cases) = fixture();
    assert_eq!(cases.len(), 11);
    for c in &cases {
        // The supervised rows use the schedule, the others the bare rule.
        let mut cpg = if c.supervise && c.name.starts_with("sched") {
            ChaoticCpg::new(c.period).unwrap()
        } else if c.supervise {
            ChaoticCpg::with_config(
                c.period,
                ControlConfig {
                    rate: Some(c.rate),
                    supervise: true,
                    budget: Some(c.budget),
                    mu_max: Some(c.mu_max),
                },
            )
            .unwrap()
        } else {
            ChaoticCpg::plain(c.period, c.rate).unwrap()
        };
        if c.supervise && c.name.starts_with("sched") {
            assert_eq!(cpg.rate(), c.rate, "{}", c.name);
        }
        let traj = run(&mut cpg, steps);
        // Chaos doubles a last-bit difference every few steps: the first 40 steps
        // to 1e-12, then the orbit the run ends on to 1e-9.
        for (t, (a, b)) in traj.iter().zip(&c.head).enumerate() {
            assert!(
                (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12,
                "{} step {t}: {a:?} vs {b:?}",
                c.name
            );
        }
        let q = measured_period(&traj, 64, 1e-6);
        assert_eq!(q, (c.q > 0).then_some(c.q), "{}", c.name);
        if c.q > 0 {
            let (a, b) = (canonical(&traj[steps - c.q..]), canonical(&c.orbit));
            for (x, y) in a.iter().zip(&b) {
                assert!(
                    (x[0] - y[0]).abs() < 1e-9 && (x[1] - y[1]).abs() < 1e-9,
                    "{}: {x:?} vs {y:?}",
                    c.name
                );
            }
        }
        if c.name == "kick6" {
            // The bare rule falls onto period 2 here; the supervisor kicks it off.
            assert!(cpg.kicks() >= 1);
        }
        if c.name.starts_with("stall") {
            // Never locks: a kick each time the budget of steps runs out.
            assert!(
                cpg.kicks() as usize > steps / (c.budget as usize + 8),
                "{}",
                c.name
            );
        }
    }
}

#[test]
fn supervised_outcomes_from_the_initial_state_match_the_documented_table() {
    // docs/algorithms/cpg.md, "Outcome table, from o = (1, 1)": period @ first step
    // from which |o(s + q) − o(s)| < 1e-6 holds to the end, and kicks.
    let table: [(u32, Option<usize>, usize, u32); 15] = [
        (2, Some(2), 72, 0),
        (3, None, 0, 13),
        (4, Some(4), 74, 0),
        (5, Some(5), 83, 0),
        (6, Some(6), 279, 0),
        (7, Some(7), 223, 0),
        (8, Some(8), 134, 0),
        (9, Some(9), 99, 0),
        (10, Some(10), 296, 0),
        (11, Some(11), 143, 0),
        (12, Some(12), 127, 0),
        (13, Some(13), 377, 0),
        (14, Some(14), 299, 0),
        (15, Some(15), 2864, 0),
        (16, Some(16), 203, 0),
    ];
    for (p, q, at, kicks) in table {
        let mut cpg = ChaoticCpg::new(Some(p)).unwrap();
        let traj = run(&mut cpg, 20_000);
        let got = measured_period(&traj, 64, 1e-6);
        assert_eq!(got, q, "p = {p}");
        if let Some(q) = q {
            assert_eq!(lock_index(&traj, q, 1e-6), at, "p = {p}");
            assert!(cpg.locked(), "p = {p}");
            let steps = cpg.lock_steps().unwrap();
            // Reported at a later window end, once p steps repeat to 1e-7.
            let steps = steps as usize;
            assert!(steps > at && steps <= at + 20 * q, "p = {p}: {steps}");
        }
        assert_eq!(cpg.kicks(), kicks, "p = {p}");
    }
    // The bare rule's columns (λ = 0.05 and 0.01) where they are short.
    for (p, rate, q, at) in [
        (2, 0.05, Some(2), 513),
        (4, 0.05, Some(4), 169),
        (6, 0.05, Some(2), 307),
        (10, 0.05, None, 0),
        (3, 0.01, Some(1), 172),
        (6, 0.01, Some(6), 181),
        (10, 0.01, Some(10), 241),
    ] {
        let mut cpg = ChaoticCpg::plain(Some(p), rate).unwrap();
        let traj = run(&mut cpg, 20_000);
        assert_eq!(measured_period(&traj, 64, 1e-6), q, "p = {p}, λ = {rate}");
        if let Some(q) = q {
            assert_eq!(lock_index(&traj, q, 1e-6), at, "p = {p}, λ = {rate}");
        }
        assert_eq!(cpg.kicks(), 0);
    }
}

#[test]
fn free_running_has_no_period_and_no_control() {
    let mut cpg = ChaoticCpg::new(None).unwrap();
    assert_eq!((cpg.period(), cpg.rate(), cpg.mu()), (None, 0.0, 0.0));
    let traj = run(&mut cpg, 10_000);
    assert_eq!(measured_period(&traj, 32, 1e-6), None);
    assert_eq!(cpg.mu(), 0.0);
    assert!(!cpg.locked());
    assert_eq!(cpg.lock_steps(), None);
    assert_eq!(cpg.steps(), 10_000);
    // Every free step is the map of the docs.
    let mut o = [1.0, 1.0];
    let mut again = ChaoticCpg::new(None).unwrap();
    for _ in 0..30 {
        let s = |x: f64| 1.0 / (1.0 + (-x).exp());
        o = [s(-22.0 * o[0] + 5.9 * o[1] - 3.4), s(-6.6 * o[0] + 3.8)];
        assert_eq!(again.step(), o);
    }
    assert_eq!(map([0.5, 0.5], [1.0, -2.0]), {
        let s = |x: f64| 1.0 / (1.0 + (-x).exp());
        [
            s(-22.0 * 0.5 + 5.9 * 0.5 - 3.4 + 1.0),
            s(-6.6 * 0.5 + 3.8 - 2.0),
        ]
    });
}

#[test]
fn period_changes_restart_the_control() {
    let mut cpg = ChaoticCpg::new(Some(4)).unwrap();
    assert_eq!(cpg.period(), Some(4));
    assert_eq!(cpg.rate(), 1.0);
    assert_eq!(cpg.config(), ControlConfig::default());
    run(&mut cpg, 500);
    assert!(cpg.locked());
    assert!(cpg.mu() > 0.0);
    assert_eq!(cpg.steps_since_switch(), 500);
    let locked_at = cpg.lock_steps().unwrap();
    // The same period is a no-op.
    let mu = cpg.mu();
    cpg.set_period(Some(4)).unwrap();
    assert_eq!((cpg.mu(), cpg.steps_since_switch()), (mu, 500));
    assert_eq!(cpg.lock_steps(), Some(locked_at));
    cpg.set_period(Some(8)).unwrap();
    assert_eq!(cpg.period(), Some(8));
    assert_eq!((cpg.mu(), cpg.steps_since_switch()), (0.0, 0));
    assert_eq!(cpg.lock_steps(), None);
    assert!(!cpg.locked());
    assert_eq!(cpg.rate(), 0.05);
    assert_eq!(cpg.steps(), 500);
    run(&mut cpg, 1500);
    assert!(cpg.locked());
    assert_eq!(cpg.steps_since_switch(), 1500);
    let e = cpg.set_period(Some(MAX_PERIOD + 1)).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "period: must be an integer in [2, 32] or None, got {}",
            MAX_PERIOD + 1
        )
    );
    assert_eq!(cpg.period(), Some(8));
    assert_eq!(
        check_period(MIN_PERIOD - 1).unwrap_err().argument(),
        "period"
    );
    assert_eq!(check_period(MIN_PERIOD).unwrap(), 2);
    assert_eq!(check_period(MAX_PERIOD).unwrap(), 32);
    cpg.set_period(None).unwrap();
    assert_eq!((cpg.period(), cpg.rate()), (None, 0.0));
}

#[test]
fn reset_and_set_state_start_over() {
    let mut cpg = ChaoticCpg::new(Some(6)).unwrap();
    let first = run(&mut cpg, 300);
    cpg.reset();
    assert_eq!(cpg.output(), [1.0, 1.0]);
    assert_eq!((cpg.steps(), cpg.kicks(), cpg.mu()), (0, 0, 0.0));
    assert_eq!(cpg.period(), Some(6));
    assert_eq!(run(&mut cpg, 300), first);
    // A new state: the next step is the free map from it, with μ = 0.
    cpg.set_state([0.3, 0.7]).unwrap();
    assert_eq!(cpg.output(), [0.3, 0.7]);
    assert_eq!((cpg.mu(), cpg.steps_since_switch()), (0.0, 0));
    assert_eq!(cpg.step(), map([0.3, 0.7], [0.0, 0.0]));
    let e = cpg.set_state([0.3, f64::NAN]).unwrap_err();
    assert_eq!(e.to_string(), "state: must be finite, got NaN");
    assert_eq!(e.argument(), "state");
    // A state set on a fresh CPG runs like the reference from there.
    let mut a = ChaoticCpg::new(Some(4)).unwrap();
    a.set_state([1.0, 1.0]).unwrap();
    let mut b = ChaoticCpg::new(Some(4)).unwrap();
    assert_eq!(run(&mut a, 200), run(&mut b, 200));
}

#[test]
fn control_settings_are_validated() {
    let cfg = |rate, budget, mu_max| ControlConfig {
        rate,
        supervise: true,
        budget,
        mu_max,
    };
    let cases = [
        (
            cfg(Some(0.0), None, None),
            "rate: must be a finite number > 0, got 0",
        ),
        (
            cfg(Some(f64::NAN), None, None),
            "rate: must be a finite number > 0, got NaN",
        ),
        (
            cfg(None, None, Some(f64::INFINITY)),
            "mu_max: must be a finite number > 0, got inf",
        ),
        (
            cfg(None, None, Some(-1.0)),
            "mu_max: must be a finite number > 0, got -1",
        ),
        (
            cfg(None, None, Some(0.0)),
            "mu_max: must be a finite number > 0, got 0",
        ),
        (cfg(None, Some(0), None), "budget: must be ≥ 1 step, got 0"),
    ];
    for (c, want) in cases {
        let e = ChaoticCpg::with_config(Some(4), c).unwrap_err();
        assert_eq!(e.to_string(), want);
    }
    let c = cfg(Some(0.2), Some(1), Some(0.5));
    let cpg = ChaoticCpg::with_config(Some(4), c).unwrap();
    assert_eq!((cpg.config(), cpg.rate()), (c, 0.2));
    assert!(ChaoticCpg::plain(Some(4), -0.1).is_err());
    assert!(ChaoticCpg::new(Some(1)).is_err());
}

#[test]
fn a_bounded_mu_stops_at_its_bound() {
    // λ = 1 and μ_max = 0.003: μ grows by λ|Δ|²/p per window and never passes the bound.
    let c = ControlConfig {
        rate: Some(1.0),
        supervise: false,
        budget: None,
        mu_max: Some(0.003),
    };
    let mut cpg = ChaoticCpg::with_config(Some(5), c).unwrap();
    let mut seen = 0.0f64;
    for _ in 0..3000 {
        cpg.step();
        assert!(cpg.mu() <= 0.003);
        seen = seen.max(cpg.mu());
    }
    assert_eq!(seen, 0.003);
    // Unbounded (the bare rule): μ goes past it.
    let mut cpg = ChaoticCpg::plain(Some(5), 1.0).unwrap();
    run(&mut cpg, 3000);
    assert!(cpg.mu() > 0.003);
}

#[test]
fn measured_period_and_lock_index_on_known_sequences() {
    // 10 transient values, then period 3 forever.
    let traj: Vec<[f64; 2]> = (0..200)
        .map(|s| {
            if s < 10 {
                [s as f64, -(s as f64)]
            } else {
                [(s % 3) as f64 * 0.1, 0.5]
            }
        })
        .collect();
    assert_eq!(measured_period(&traj, 64, 1e-6), Some(3));
    assert_eq!(measured_period(&traj, 2, 1e-6), None);
    assert_eq!(lock_index(&traj, 3, 1e-6), 10);
    // Too short for even q = 1 (span 42 + 1).
    assert_eq!(measured_period(&traj[..42], 64, 1e-6), None);
    let constant = vec![[0.25, 0.75]; 43];
    assert_eq!(measured_period(&constant, 64, 1e-6), Some(1));
    assert_eq!(lock_index(&constant, 1, 1e-6), 0);
    // Differences at the tolerance count as different, in either coordinate.
    let mut t = constant.clone();
    t[42][1] += 1e-6;
    assert_eq!(measured_period(&t, 1, 1e-6), None);
    assert_eq!(lock_index(&t, 1, 1e-6), 42);
    let mut t = constant.clone();
    t[42][0] -= 2e-6;
    assert_eq!(lock_index(&t, 1, 1e-6), 42);
    // A difference of exactly the tolerance (1e-6 − 0 is exact) does not repeat.
    for c in 0..2 {
        let mut t = vec![[0.0, 0.0]; 43];
        t[42][c] = 1e-6;
        assert_eq!(measured_period(&t, 1, 1e-6), None, "coordinate {c}");
        t[42][c] = 0.999e-6;
        assert_eq!(measured_period(&t, 1, 1e-6), Some(1), "coordinate {c}");
    }
}

#[test]
fn a_lock_needs_fresh_history_after_a_new_state() {
    // Locked at p = 4, then put back on the same orbit: the ring buffer still
    // holds the orbit, but a lock is only reported once p + p new steps repeat.
    let mut cpg = ChaoticCpg::new(Some(4)).unwrap();
    run(&mut cpg, 400);
    assert!(cpg.locked());
    cpg.set_state(cpg.output()).unwrap();
    assert_eq!(cpg.lock_steps(), None);
    let mut first = None;
    for k in 1..=40u64 {
        cpg.step();
        if cpg.locked() && first.is_none() {
            first = Some(k);
        }
    }
    // Not before 2p = 8 steps of new history, and at the latest two windows of
    // p + 1 steps on.
    let first = first.unwrap();
    assert!((8..=10).contains(&first), "{first}");
    assert!(cpg.lock_steps().unwrap() >= 8);
}

#[test]
fn a_period_must_hold_over_the_whole_span() {
    // Period 2 over the last 43 samples only: q = 2 needs 2·2 + 40 = 44.
    let traj: Vec<[f64; 2]> = (0..200)
        .map(|s| {
            if s >= 157 {
                [(s % 2) as f64, 0.5]
            } else {
                [s as f64 * 0.001, -(s as f64)]
            }
        })
        .collect();
    assert_eq!(measured_period(&traj, 64, 1e-6), None);
    assert_eq!(measured_period(&traj[1..], 64, 1e-6), None);
    // Periodic over span + q = 46 samples and it counts.
    let mut t = traj.clone();
    for s in 154..157 {
        t[s] = [(s % 2) as f64, 0.5];
    }
    assert_eq!(measured_period(&t, 64, 1e-6), Some(2));
}

#[test]
fn the_schedule_is_the_measured_table() {
    // default_schedule's table (lock_table scan, docs/algorithms/cpg.md): pinned so
    // that a change to it is deliberate; p ≤ 16 is also checked by its outcomes.
    let want: [(u32, f64, f64, u32); 31] = [
        (2, 1.0, 0.2, 1500),
        (3, 0.05, f64::INFINITY, 1500),
        (4, 1.0, 0.12, 600),
        (5, 1.0, 0.2, 1500),
        (6, 1.0, 0.016, 600),
        (7, 1.0, 0.016, 1500),
        (8, 0.05, 0.016, 400),
        (9, 1.0, 0.06, 1500),
        (10, 0.1, 0.016, 1500),
        (11, 1.0, 0.03, 100_000),
        (12, 1.0, 0.045, 600),
        (13, 1.0, 0.016, 1500),
        (14, 1.0, 0.004, 100_000),
        (15, 1.0, 0.002, 100_000),
        (16, 1.0, 0.03, 1500),
        (17, 0.1, 0.002, 100_000),
        (18, 0.1, 0.002, 100_000),
        (19, 1.0, 0.016, 1500),
        (20, 1.0, 0.008, 100_000),
        (21, 1.0, 0.002, 100_000),
        (22, 0.1, 0.001, 1500),
        (23, 1.0, 0.001, 100_000),
        (24, 0.1, 0.0005, 1500),
        (25, 1.0, 0.002, 100_000),
        (26, 1.0, 0.0005, 100_000),
        (27, 0.1, 0.002, 100_000),
        (28, 1.0, 0.002, 100_000),
        (29, 0.005, 0.0005, 100_000),
        (30, 1.0, 0.008, 100_000),
        (31, 0.1, 0.0005, 100_000),
        (32, 0.005, 0.001, 100_000),
    ];
    for (p, rate, mu_max, budget) in want {
        let s = crate::chaotic::default_schedule(p);
        assert_eq!(
            (s.rate, s.mu_max, s.budget),
            (rate, mu_max, budget),
            "p = {p}"
        );
        assert_eq!(ChaoticCpg::new(Some(p)).unwrap().rate(), rate, "p = {p}");
    }
}

/// The bytes of a period-p CPG at the end of a control window (k = p: its next step
/// runs the supervisor), with `history` as its last states (oldest first, the last
/// the current state), `filled` states counted as recorded and the given counters.
/// The fields are those of `ChaoticCpg::write_to`, in its order.
fn window_end_bytes(
    p: u32,
    history: &[[f64; 2]],
    filled: usize,
    [t, switched_at, attempt_start]: [u64; 3],
) -> Vec<u8> {
    let o = *history.last().unwrap();
    let mut ring = [[0.0; 2]; 64];
    for (back, h) in history.iter().rev().enumerate() {
        ring[(t as usize - back) % 64] = *h;
    }
    bioavoid_snapshot::write("ChaoticCpg", 1, |w| {
        w.opt_f64(None);
        w.bool(true);
        w.opt_u32(None);
        w.opt_f64(None);
        w.opt_u32(Some(p));
        w.f64s(&o);
        w.f64(0.0);
        w.u32(p);
        w.f64s(&o);
        w.f64s(ring.as_flattened());
        w.usize(filled);
        w.u64(t);
        w.u64(switched_at);
        w.u64(attempt_start);
        w.bool(false);
        w.opt_u64(None);
        w.u32(0);
    })
}

/// A supervised period-2 CPG at step 63, switched to p = 2 at step 10, whose next
/// step ends a window with `history` as its last states.
fn period_2_window_end(history: &[[f64; 2]]) -> ChaoticCpg {
    ChaoticCpg::from_snapshot(&window_end_bytes(2, history, history.len(), [63, 10, 63])).unwrap()
}

#[test]
fn a_lock_needs_repeats_closer_than_lock_tol() {
    let (x, y) = ([1e-7, 0.5], [0.9, 0.1]);
    // o(s) − o(s − 2) is 0 and then exactly 1e-7 (1e-7 − 0 is exact): not locked.
    let mut cpg = period_2_window_end(&[[0.0, 0.5], y, x, y]);
    cpg.step();
    assert!(!cpg.locked());
    assert_eq!((cpg.lock_steps(), cpg.kicks()), (None, 0));
    // An exact repeat locks; the lock is counted from the switch at step 10 to the
    // window end at step 63.
    let mut cpg = period_2_window_end(&[x, y, x, y]);
    cpg.step();
    assert!(cpg.locked());
    assert_eq!((cpg.lock_steps(), cpg.kicks()), (Some(53), 0));
}

#[test]
fn a_repeat_with_a_proper_divisor_of_p_is_kicked_unless_it_is_divisor_tol_apart() {
    // A fixed point also repeats with period 2, but it repeats with 1 | 2: a kick
    // moves each coordinate to 0.05 + 0.9·frac(o + c), c = (√5 − 1)/2 and √2 − 1.
    let z = [0.3, 0.7];
    let mut cpg = period_2_window_end(&[z; 4]);
    let kicked = cpg.step();
    assert!(!cpg.locked());
    assert_eq!((cpg.lock_steps(), cpg.kicks()), (None, 1));
    let c = [(5f64.sqrt() - 1.0) / 2.0, 2f64.sqrt() - 1.0];
    let want = [0.05 + 0.9 * (0.3 + c[0]), 0.05 + 0.9 * (0.7 + c[1] - 1.0)];
    assert!((kicked[0] - want[0]).abs() < 1e-15, "{kicked:?}");
    assert!((kicked[1] - want[1]).abs() < 1e-15, "{kicked:?}");
    // Neighbours exactly 1e-4 apart (1e-4 − 0 is exact) are a true period-2 orbit.
    let (x, y) = ([1e-4, 0.5], [0.0, 0.5]);
    let mut cpg = period_2_window_end(&[x, y, x, y]);
    cpg.step();
    assert!(cpg.locked());
    assert_eq!((cpg.lock_steps(), cpg.kicks()), (Some(53), 0));
}

#[test]
fn a_lock_is_seen_with_exactly_two_periods_of_history() {
    let (x, y) = ([0.2, 0.5], [0.9, 0.1]);
    let at = |filled| {
        let bytes = window_end_bytes(2, &[x, y, x, y], filled, [63, 10, 63]);
        let mut cpg = ChaoticCpg::from_snapshot(&bytes).unwrap();
        cpg.step();
        cpg.locked()
    };
    // o(s) = o(s − 2) for the last 2 steps needs 2 + 2 recorded states.
    assert!(at(4));
    assert!(!at(3));
}

#[test]
fn restored_counters_are_checked_each_on_its_own() {
    let (x, y) = ([0.2, 0.5], [0.9, 0.1]);
    let bytes = |filled, counters| window_end_bytes(2, &[x, y, x, y], filled, counters);
    ChaoticCpg::from_snapshot(&bytes(64, [63, 63, 63])).unwrap();
    let bad = [
        (
            0,
            [63, 10, 63],
            "0 states recorded (1..=64), step 63, switched at 10, attempt started at 63",
        ),
        (
            65,
            [63, 10, 63],
            "65 states recorded (1..=64), step 63, switched at 10, attempt started at 63",
        ),
        (
            4,
            [63, 64, 63],
            "4 states recorded (1..=64), step 63, switched at 64, attempt started at 63",
        ),
        (
            4,
            [63, 10, 64],
            "4 states recorded (1..=64), step 63, switched at 10, attempt started at 64",
        ),
    ];
    for (filled, counters, want) in bad {
        let e = ChaoticCpg::from_snapshot(&bytes(filled, counters)).unwrap_err();
        assert_eq!(e.argument(), "state");
        assert_eq!(
            e.reason(),
            format!("ChaoticCpg snapshot does not fit: counters: {want}")
        );
    }
}
