//! The Hopf network against references written from the module's equations
//! (seed 004 eqs. 5–7): an independent RK4 of the polar-coupled field, the phase
//! warp, the joint mapping, the exact critically damped filter, the modulation
//! rule and the step guard, plus every validation error.

use std::f64::consts::{PI, TAU};

use crate::error::CpgError;
use crate::hopf::{
    check_offsets, proximity, Direction, HopfNetwork, Integrator, ModulationGains, NetworkSpec,
    OscillatorSpec,
};
use crate::{GECKO_DUTY, GECKO_LEGS};

fn osc(name: &str, mu: f64, duty: f64, phase: f64) -> OscillatorSpec {
    OscillatorSpec {
        name: name.into(),
        mu,
        duty,
        leader: 0,
        amplitude: 0.5,
        bias: 0.1,
        stance_gain: 1.0,
        stance_bias: 0.1,
        phase,
    }
}

/// One oscillator, no coupling.
fn single(mu: f64, alpha: f64, frequency: f64) -> NetworkSpec {
    NetworkSpec {
        oscillators: vec![osc("a", mu, 0.5, 0.0)],
        coupling: vec![0.0],
        alpha,
        frequency,
        switch_steepness: 20.0,
        amplitude_rate: 20.0,
        stance_of: vec![0],
        left: vec![],
        right: vec![],
    }
}

/// Three coupled oscillators with unequal μ and K, and a left and right side.
fn trio() -> NetworkSpec {
    NetworkSpec {
        oscillators: vec![
            osc("a", 1.0, 0.5, 0.0),
            osc("b", 2.0, 0.7, 2.0),
            osc("c", 0.5, 0.3, -1.0),
        ],
        coupling: vec![0.0, 1.5, 0.5, 2.0, 0.0, 1.0, 0.7, 0.3, 0.0],
        alpha: 4.0,
        frequency: 0.8,
        switch_steepness: 5.0,
        amplitude_rate: 3.0,
        stance_of: vec![1, 2],
        left: vec![1],
        right: vec![2],
    }
}

/// d(x, y)/dt in polar form: ṙ = α(μ − r²)r, φ̇_i = ω + Σ_j K_ij sin(φ_j − φ_i − φ_ij),
/// φ_ij = θ_j − θ_i (the module docs), converted back to Cartesian.
fn field(
    s: &[[f64; 2]],
    mu: &[f64],
    alpha: f64,
    omega: f64,
    k: &[f64],
    th: &[f64],
) -> Vec<[f64; 2]> {
    let n = s.len();
    let phi: Vec<f64> = s.iter().map(|v| v[1].atan2(v[0])).collect();
    (0..n)
        .map(|i| {
            let [x, y] = s[i];
            let r = x.hypot(y);
            let coupling: f64 = (0..n)
                .filter(|&j| j != i)
                .map(|j| k[i * n + j] * (phi[j] - phi[i] - (th[j] - th[i])).sin())
                .sum();
            let w = omega + coupling;
            let rdot = alpha * (mu[i] - r * r) * r;
            // (ẋ, ẏ) = ṙ·(cos φ, sin φ) + r·φ̇·(−sin φ, cos φ)
            let (c, sn) = (x / r, y / r);
            [rdot * c - r * w * sn, rdot * sn + r * w * c]
        })
        .collect()
}

type State = Vec<[f64; 2]>;

fn rk4(s: &[[f64; 2]], dt: f64, f: &dyn Fn(&[[f64; 2]]) -> State) -> State {
    let add = |a: &[[f64; 2]], b: &[[f64; 2]], h: f64| -> Vec<[f64; 2]> {
        a.iter()
            .zip(b)
            .map(|(p, q)| [p[0] + h * q[0], p[1] + h * q[1]])
            .collect()
    };
    let k1 = f(s);
    let k2 = f(&add(s, &k1, dt / 2.0));
    let k3 = f(&add(s, &k2, dt / 2.0));
    let k4 = f(&add(s, &k3, dt));
    (0..s.len())
        .map(|i| {
            let c = |q: usize| {
                s[i][q] + dt / 6.0 * (k1[i][q] + 2.0 * k2[i][q] + 2.0 * k3[i][q] + k4[i][q])
            };
            [c(0), c(1)]
        })
        .collect()
}

fn max_diff(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p[0] - q[0]).abs().max((p[1] - q[1]).abs()))
        .fold(0.0, f64::max)
}

fn mus(spec: &NetworkSpec) -> Vec<f64> {
    spec.oscillators.iter().map(|o| o.mu).collect()
}

fn phases(spec: &NetworkSpec) -> Vec<f64> {
    spec.oscillators.iter().map(|o| o.phase).collect()
}

#[test]
fn rk4_and_euler_follow_an_independent_integration_of_the_field() {
    for spec in [trio(), NetworkSpec::gecko()] {
        let (mu, th) = (mus(&spec), phases(&spec));
        let (alpha, omega, k) = (spec.alpha, TAU * spec.frequency, spec.coupling.clone());
        let f = |s: &[[f64; 2]]| field(s, &mu, alpha, omega, &k, &th);
        let dt = 2e-3;
        let mut net = HopfNetwork::new(spec.clone(), Integrator::Rk4).unwrap();
        net.randomize(11);
        let mut want = net.state().to_vec();
        for _ in 0..300 {
            net.step(dt).unwrap();
            want = rk4(&want, dt, &f);
        }
        let d = max_diff(net.state(), &want);
        assert!(d < 1e-11, "RK4: {d}");
        assert!((net.time() - 300.0 * dt).abs() < 1e-12);

        let mut net = HopfNetwork::new(spec.clone(), Integrator::Euler).unwrap();
        assert_eq!(net.integrator(), Integrator::Euler);
        net.randomize(12);
        let mut want = net.state().to_vec();
        for _ in 0..300 {
            net.step(dt).unwrap();
            let d = f(&want);
            want = want
                .iter()
                .zip(&d)
                .map(|(s, d)| [s[0] + dt * d[0], s[1] + dt * d[1]])
                .collect();
        }
        let d = max_diff(net.state(), &want);
        assert!(d < 1e-11, "Euler: {d}");
        // Switching the integrator takes effect at the next step.
        net.set_integrator(Integrator::Rk4);
        assert_eq!(net.integrator(), Integrator::Rk4);
        net.step(dt).unwrap();
        let want = rk4(&want, dt, &f);
        assert!(max_diff(net.state(), &want) < 1e-11);
    }
}

#[test]
fn a_lone_oscillator_turns_at_exactly_its_frequency_on_the_limit_cycle() {
    // On r = √μ the field is a pure rotation at ω: after t the phase is ω·t.
    let mut net = HopfNetwork::new(single(2.25, 5.0, 0.5), Integrator::Rk4).unwrap();
    assert_eq!(net.state(), &[[1.5, 0.0]]);
    net.set_frequency(2.0).unwrap();
    assert_eq!(net.frequency(), 2.0);
    let dt = 1e-3;
    for _ in 0..100 {
        net.step(dt).unwrap();
    }
    let want = TAU * 2.0 * 0.1;
    assert!(
        (net.phase_angles()[0] - want).abs() < 1e-9,
        "{:?}",
        net.phase_angles()
    );
    let [x, y] = net.state()[0];
    assert!((x.hypot(y) - 1.5).abs() < 1e-9);
    let e = net.set_frequency(0.0).unwrap_err();
    assert_eq!(e.to_string(), "hz: must be a finite number > 0, got 0");
    assert_eq!(net.frequency(), 2.0);
}

#[test]
fn the_origin_is_an_equilibrium_and_other_starts_reach_radius_sqrt_mu() {
    let mut net = HopfNetwork::new(single(1.0, 10.0, 1.0), Integrator::Rk4).unwrap();
    net.set_state(&[[0.0, 0.0]]).unwrap();
    net.step(1e-3).unwrap();
    assert_eq!(net.state(), &[[0.0, 0.0]]);
    // Radial equation alone: r(t) of ṙ = α(μ − r²)r from r0 is
    // r = √μ / √(1 + (μ/r0² − 1)·e^{−2αμt}).
    net.set_state(&[[0.0, 0.2]]).unwrap();
    let dt = 1e-3;
    for _ in 0..200 {
        net.step(dt).unwrap();
    }
    let t: f64 = 0.2;
    let want = 1.0 / (1.0 + (1.0 / 0.04 - 1.0) * (-2.0 * 10.0 * t).exp()).sqrt();
    let [x, y] = net.state()[0];
    assert!((x.hypot(y) - want).abs() < 1e-8, "{} vs {want}", x.hypot(y));
}

#[test]
fn coupling_pulls_the_phases_to_the_desired_offsets() {
    let spec = trio();
    let mut net = HopfNetwork::new(spec, Integrator::Rk4).unwrap();
    net.randomize(5);
    for _ in 0..20_000 {
        net.step(1e-3).unwrap();
    }
    let ph = net.phase_angles();
    let th = net.target_phases().to_vec();
    assert_eq!(th, vec![0.0, 2.0, -1.0]);
    for i in 0..3 {
        for j in 0..3 {
            let d = crate::kinematics::wrap_pi(ph[j] - ph[i] - (th[j] - th[i]));
            assert!(d.abs() < 1e-6, "{i} {j}: {d}");
        }
    }
    // The offsets matrix is φ_ij = θ_j − θ_i, wrapped.
    let m = net.phase_offsets();
    assert!((m[1] - 2.0).abs() < 1e-15 && (m[3] + 2.0).abs() < 1e-15);
    assert!((m[2 * 3 + 1] - crate::kinematics::wrap_pi(3.0)).abs() < 1e-15);
    assert_eq!((m[0], m[4], m[8]), (0.0, 0.0, 0.0));
}

#[test]
fn new_offsets_and_coupling_change_where_the_phases_settle() {
    let mut net = HopfNetwork::new(trio(), Integrator::Rk4).unwrap();
    let th = [0.0, -1.0, 0.5];
    let n = 3;
    let mut m = vec![0.0; 9];
    for i in 0..n {
        for j in 0..n {
            m[i * n + j] = th[j] - th[i];
        }
    }
    net.set_phase_offsets(&m).unwrap();
    assert_eq!(net.target_phases(), &th);
    for _ in 0..20_000 {
        net.step(1e-3).unwrap();
    }
    let ph = net.phase_angles();
    for j in 1..n {
        let d = crate::kinematics::wrap_pi(ph[j] - ph[0] - th[j]);
        assert!(d.abs() < 1e-6, "{j}: {d}");
    }
    // Without coupling the phase differences stay where they are.
    net.set_coupling(&[0.0; 9]).unwrap();
    assert_eq!(net.spec().coupling, vec![0.0; 9]);
    net.set_state(&[[1.0, 0.0], [0.0, 2f64.sqrt()], [-(0.5f64.sqrt()), 0.0]])
        .unwrap();
    for _ in 0..2000 {
        net.step(1e-3).unwrap();
    }
    let ph = net.phase_angles();
    let d1 = crate::kinematics::wrap_pi(ph[1] - ph[0] - PI / 2.0);
    let d2 = crate::kinematics::wrap_pi(ph[2] - ph[0] - PI);
    assert!(d1.abs() < 1e-9 && d2.abs() < 1e-9, "{d1} {d2}");
    let e = net.set_coupling(&[0.0; 4]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "coupling: expected an 3×3 matrix, got 4 values"
    );
    let e = net
        .set_coupling(&[0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "coupling: every K_ij must be finite and ≥ 0, got -1"
    );
    let e = net.set_coupling(&[f64::NAN; 9]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "coupling: every K_ij must be finite and ≥ 0, got NaN"
    );
    assert_eq!(net.spec().coupling, vec![0.0; 9]);
}

/// ψ(φ) of the module docs for stance fraction β.
fn psi(phi: f64, beta: f64) -> f64 {
    let split = TAU * (1.0 - beta);
    if phi < split {
        PI * phi / split
    } else {
        PI + PI * (phi - split) / (TAU * beta)
    }
}

#[test]
fn the_phase_warp_puts_stance_in_exactly_the_duty_fraction() {
    let spec = trio(); // duties 0.5, 0.7, 0.3
    let mut net = HopfNetwork::new(spec.clone(), Integrator::Rk4).unwrap();
    let r = [1.0, 2f64.sqrt(), 0.5f64.sqrt()];
    for k in 0..64 {
        let phi = (k as f64 + 0.5) * TAU / 64.0;
        let state: Vec<[f64; 2]> = (0..3)
            .map(|i| [0.8 * r[i] * phi.cos(), 0.8 * r[i] * phi.sin()])
            .collect();
        net.set_state(&state).unwrap();
        for i in 0..3 {
            let beta = spec.oscillators[i].duty;
            let w = net.warped(i);
            let want = if beta == 0.5 {
                state[i]
            } else {
                let p = psi(phi, beta);
                [0.8 * r[i] * p.cos(), 0.8 * r[i] * p.sin()]
            };
            assert!(
                (w[0] - want[0]).abs() < 1e-12 && (w[1] - want[1]).abs() < 1e-12,
                "{i} at {phi}: {w:?} vs {want:?}"
            );
        }
        // stance_of = [1, 2]: stance while φ ≥ 2π(1 − β).
        let want: Vec<bool> = [1, 2]
            .iter()
            .map(|&i| phi >= TAU * (1.0 - spec.oscillators[i].duty))
            .collect();
        assert_eq!(net.stance(), want, "{phi}");
    }
    // Negative angles are read modulo 2π.
    net.set_state(&[[1.0, 0.0], [0.0, -(2f64.sqrt())], [1.0, 0.0]])
        .unwrap();
    let p = psi(1.5 * PI, 0.7);
    let w = net.warped(1);
    let want = [2f64.sqrt() * p.cos(), 2f64.sqrt() * p.sin()];
    assert!((w[0] - want[0]).abs() < 1e-12 && (w[1] - want[1]).abs() < 1e-12);
}

#[test]
fn the_warp_at_exactly_the_start_of_stance_is_psi_pi() {
    // β = 0.542: there π·split/split rounds one ulp off π, the stance branch
    // π + π·0/(2πβ) does not.
    let beta = 0.542;
    let mut spec = single(1.0, 1.0, 1.0);
    spec.oscillators[0].duty = beta;
    let mut net = HopfNetwork::new(spec, Integrator::Rk4).unwrap();
    let split = TAU * (1.0 - beta);
    // A state whose angle is exactly 2π(1 − β): the nearest y that atan2 maps there.
    let (x, y0) = (split.cos(), split.sin());
    let y = (0..64i64)
        .flat_map(|k| [k, -k])
        .map(|k| f64::from_bits((y0.to_bits() as i64 + k) as u64))
        .find(|y| y.atan2(x).rem_euclid(TAU) == split)
        .expect("a y at the split angle");
    net.set_state(&[[x, y]]).unwrap();
    let r = (x * x + y * y).sqrt();
    let w = net.warped(0);
    assert_eq!(w, [r * PI.cos(), r * PI.sin()]);
}

#[test]
fn an_oscillator_at_radius_1e_minus_12_counts_as_the_origin_for_the_coupling() {
    // Two oscillators coupled both ways (K = 2, offsets 0); oscillator 0 at
    // r² = 1e-24 exactly has no phase: it neither pulls oscillator 1 nor is pulled.
    let mut spec = single(1.0, 3.0, 1.0);
    spec.oscillators = vec![osc("a", 1.0, 0.5, 0.0), osc("b", 1.0, 0.5, 0.0)];
    spec.coupling = vec![0.0, 2.0, 2.0, 0.0];
    let mut net = HopfNetwork::new(spec, Integrator::Euler).unwrap();
    let r0: f64 = 1e-12;
    assert_eq!(r0 * r0, 1e-24);
    net.set_state(&[[r0, 0.0], [0.0, 1.0]]).unwrap();
    let dt = 1e-3;
    net.step(dt).unwrap();
    // One Euler step of the uncoupled field: oscillator 1 on its limit cycle only
    // turns (ẋ = −ω), oscillator 0 grows at α(μ − r²) and turns at ω.
    let omega = TAU;
    assert_eq!(net.state()[1], [-omega * dt, 1.0]);
    let [x, y] = net.state()[0];
    assert!((x - r0 * (1.0 + 3.0 * dt)).abs() < 1e-27, "{x}");
    assert!((y - r0 * omega * dt).abs() < 1e-27, "{y}");
}

#[test]
fn joint_angles_follow_the_linear_and_the_blended_mappings() {
    let mut spec = trio();
    // Oscillator 1 has a separate stance mapping led by oscillator 2; 0 and 2 are linear.
    spec.oscillators[1].leader = 2;
    spec.oscillators[1].stance_gain = 0.4;
    spec.oscillators[1].stance_bias = -0.3;
    // Oscillator 2 is blended too, led by itself.
    spec.oscillators[2].stance_gain = 2.0;
    spec.oscillators[2].leader = 2;
    let mut net = HopfNetwork::new(spec.clone(), Integrator::Rk4).unwrap();
    let b = spec.switch_steepness;
    for k in 0..16 {
        let phi = k as f64 * TAU / 16.0 + 0.1;
        let state: Vec<[f64; 2]> = spec
            .oscillators
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let r = o.mu.sqrt() * (1.0 + 0.1 * i as f64);
                [r * (phi + i as f64).cos(), r * (phi + i as f64).sin()]
            })
            .collect();
        net.set_state(&state).unwrap();
        let got = net.joint_angles();
        let mut into = vec![0.0; 3];
        net.joint_angles_into(&mut into);
        assert_eq!(got, into);
        let wx = |i: usize| net.warped(i);
        for (i, o) in spec.oscillators.iter().enumerate() {
            let x = wx(i)[0];
            let swing = o.amplitude * x + o.bias;
            let want = if o.stance_gain == 1.0 && o.stance_bias == o.bias {
                swing
            } else {
                let l = o.leader;
                let y = wx(l)[1] / spec.oscillators[l].mu.sqrt();
                let w = 1.0 / (1.0 + (-b * y).exp());
                w * swing + (1.0 - w) * (o.stance_gain * o.amplitude * x + o.stance_bias)
            };
            assert!((got[i] - want).abs() < 1e-14, "{i}: {} vs {want}", got[i]);
        }
    }
}

#[test]
fn a_stance_bias_alone_makes_a_joint_blended() {
    // Stance gain 1 but stance bias 0.6 ≠ bias 0.1: the stance mapping still differs.
    let mut spec = single(1.0, 1.0, 1.0);
    spec.oscillators[0].stance_bias = 0.6;
    let b = spec.switch_steepness;
    let mut net = HopfNetwork::new(spec, Integrator::Rk4).unwrap();
    for y in [-1.0, 1.0] {
        // x̃ = 0: the swing map gives the bias 0.1, the stance map the stance bias 0.6.
        net.set_state(&[[0.0, y]]).unwrap();
        let w = 1.0 / (1.0 + (-b * y).exp());
        let want = w * 0.1 + (1.0 - w) * 0.6;
        let got = net.joint_angles()[0];
        assert!((got - want).abs() < 1e-15, "ỹ = {y}: {got} vs {want}");
    }
    // Mid-stance it is the stance bias (to 1e-8).
    net.set_state(&[[0.0, -1.0]]).unwrap();
    assert!((net.joint_angles()[0] - 0.6).abs() < 1e-8);
}

#[test]
fn stance_starts_after_a_warped_y_of_exactly_zero() {
    // φ = 0 starts the swing (ψ = 0, ỹ = ±0): not stance, whatever the duty.
    let spec = trio(); // stance_of = [1, 2], duties 0.7 and 0.3
    let mut net = HopfNetwork::new(spec, Integrator::Rk4).unwrap();
    for y in [0.0, -0.0] {
        net.set_state(&[[1.0, y], [1.0, y], [0.5, y]]).unwrap();
        assert_eq!(net.warped(1)[1], 0.0);
        assert_eq!(net.warped(2)[1], 0.0);
        assert_eq!(net.stance(), vec![false, false], "y = {y}");
    }
    let mut single_net = HopfNetwork::new(single(1.0, 1.0, 1.0), Integrator::Rk4).unwrap();
    single_net.set_state(&[[1.0, -0.0]]).unwrap();
    assert_eq!(single_net.stance(), vec![false]);
}

/// Critically damped approach from rest: x(t) = x* + (x0 − x*)(1 + λt)e^{−λt}.
fn damped(x0: f64, target: f64, lambda: f64, t: f64) -> f64 {
    target + (x0 - target) * (1.0 + lambda * t) * (-lambda * t).exp()
}

#[test]
fn amplitudes_and_biases_follow_the_exact_critically_damped_filter() {
    let spec = trio();
    let lambda = spec.amplitude_rate;
    let mut net = HopfNetwork::new(spec.clone(), Integrator::Rk4).unwrap();
    let a0: Vec<f64> = spec.oscillators.iter().map(|o| o.amplitude).collect();
    let b0: Vec<f64> = spec.oscillators.iter().map(|o| o.bias).collect();
    let a1 = [0.9, -0.2, 0.0];
    let b1 = [0.4, 0.1, -0.6];
    net.set_amplitudes(&a1).unwrap();
    net.set_biases(&b1).unwrap();
    assert_eq!(net.target_amplitudes(), &a1);
    assert_eq!(net.amplitudes(), &a0[..]);
    // An uneven dt: the filter is exact, so only the elapsed time matters.
    let mut t = 0.0;
    for dt in [1e-3, 4e-3, 2.5e-3, 1e-2, 3e-3] {
        net.step(dt).unwrap();
        t += dt;
        for i in 0..3 {
            let a = damped(a0[i], a1[i], lambda, t);
            assert!((net.amplitudes()[i] - a).abs() < 1e-13, "{i} at {t}");
            let b = damped(b0[i], b1[i], lambda, t);
            assert!((net.biases()[i] - b).abs() < 1e-13, "{i} at {t}");
        }
    }
    // The stance bias moves by the same amount as the bias: a linear joint stays linear.
    for _ in 0..20_000 {
        net.step(1e-3).unwrap();
    }
    for i in 0..3 {
        // Within a few ulps of the targets: at this slow rate the last step's
        // change rounds away before the filter's snap to the target.
        assert!((net.amplitudes()[i] - a1[i]).abs() < 1e-13, "{i}");
        assert!((net.biases()[i] - b1[i]).abs() < 1e-13, "{i}");
    }
    let m = net.joint_angles();
    for i in 0..3 {
        let x = net.warped(i)[0];
        // Linear: stance_gain 1 and stance bias b0 + (b1 − b0) = b1.
        assert!((m[i] - (a1[i] * x + b1[i])).abs() < 1e-12, "{i}");
    }
    let e = net.set_amplitudes(&[0.0; 2]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "amplitudes: expected 3 values (one per oscillator), got 2"
    );
    let e = net.set_amplitudes(&[0.0, f64::INFINITY, 0.0]).unwrap_err();
    assert_eq!(e.to_string(), "amplitudes: must be finite, got inf");
    let e = net.set_biases(&[0.0; 4]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "biases: expected 3 values (one per oscillator), got 4"
    );
    let e = net.set_biases(&[f64::NAN, 0.0, 0.0]).unwrap_err();
    assert_eq!(e.to_string(), "biases: must be finite, got NaN");
    assert_eq!(net.target_amplitudes(), &a1);
}

#[test]
fn retargeting_to_where_an_amplitude_is_lets_it_coast_on_its_velocity() {
    let spec = single(1.0, 1.0, 1.0);
    let lambda = spec.amplitude_rate;
    let mut net = HopfNetwork::new(spec, Integrator::Rk4).unwrap();
    net.set_amplitudes(&[0.9]).unwrap();
    for _ in 0..50 {
        net.step(1e-3).unwrap();
    }
    // From rest at 0.5 towards 0.9 for t1 = 0.05 s: ẋ = (0.9 − 0.5)·λ²t1·e^{−λt1}.
    let t1 = 0.05;
    let v1 = 0.4 * lambda * lambda * t1 * (-lambda * t1).exp();
    let x1 = net.amplitudes()[0];
    assert!((x1 - damped(0.5, 0.9, lambda, t1)).abs() < 1e-13);
    // The new target is where it is (an error of exactly 0) but it still moves:
    // e(t) = v1·t·e^{−λt} past the target, then back.
    net.set_amplitudes(&[x1]).unwrap();
    let mut t = 0.0;
    for _ in 0..10 {
        net.step(1e-3).unwrap();
        t += 1e-3;
        let want = x1 + v1 * t * (-lambda * t).exp();
        assert!((net.amplitudes()[0] - want).abs() < 1e-12, "at {t}");
    }
    assert!(net.amplitudes()[0] - x1 > 0.02);
}

#[test]
fn a_target_a_hair_away_is_approached_not_snapped_to() {
    // 1e-13 away: after one step the error is still ≈ 1e-13, far above the snap
    // threshold 1e-15·(1 + |target|), although the rate is already below 1e-13.
    let spec = single(1.0, 1.0, 1.0);
    let lambda = spec.amplitude_rate;
    let mut net = HopfNetwork::new(spec, Integrator::Rk4).unwrap();
    let target = 0.5 + 1e-13;
    net.set_amplitudes(&[target]).unwrap();
    net.step(1e-3).unwrap();
    let got = net.amplitudes()[0];
    let want = damped(0.5, target, lambda, 1e-3);
    assert!((got - want).abs() < 1e-15, "{got} vs {want}");
    assert!(target - got > 0.9e-13, "{got}");
}

#[test]
fn a_blended_joints_stance_bias_follows_the_bias_change() {
    // Gecko knee: stance bias 50°, bias 15°; a bias change of +5° moves both.
    let mut net = HopfNetwork::gecko();
    let deg = PI / 180.0;
    let mut b: Vec<f64> = net.biases().to_vec();
    b[1] += 5.0 * deg;
    net.set_biases(&b).unwrap();
    for _ in 0..5000 {
        net.step(1e-3).unwrap();
    }
    // Knee angle at mid-stance (ỹ = −1, x̃ = 0, blend w ≈ 0): the stance bias.
    let mut state = net.state().to_vec();
    let phi = TAU * (1.0 - GECKO_DUTY / 2.0);
    state[1] = [phi.cos(), phi.sin()];
    net.set_state(&state).unwrap();
    let w = 1.0 / (1.0 + 20f64.exp());
    let swing = 20.0 * deg;
    let stance = 55.0 * deg;
    let want = w * swing + (1.0 - w) * stance;
    assert!((net.joint_angles()[1] - want).abs() < 1e-12);
}

#[test]
fn modulation_applies_the_obstacle_rule_to_the_base() {
    let spec = trio();
    let mut net = HopfNetwork::new(spec.clone(), Integrator::Rk4).unwrap();
    let gains = ModulationGains {
        k_amplitude: vec![0.1, -0.2, 0.3],
        k_omega: 0.5,
        delta_phi: 0.6,
        rho_max: 2.0,
    };
    let a0: Vec<f64> = spec.oscillators.iter().map(|o| o.amplitude).collect();
    for (dir, shift) in [
        (Direction::Left, 0.3),
        (Direction::Right, -0.3),
        (Direction::Front, 0.0),
    ] {
        // ρ = 0.5 of ρ_max = 2: f = 0.75.
        net.modulate(dir, 0.5, &gains).unwrap();
        let f = 0.75;
        assert!((net.frequency() - 0.8 * (1.0 - 0.5 * f)).abs() < 1e-15);
        for i in 0..3 {
            let want = a0[i] + gains.k_amplitude[i] * f;
            assert!((net.target_amplitudes()[i] - want).abs() < 1e-15);
        }
        // left = [1] gains +Δφ/2, right = [2] loses it (for Left; reversed for Right).
        let th = net.target_phases();
        assert!((th[0] - 0.0).abs() < 1e-15);
        assert!((th[1] - (2.0 + shift)).abs() < 1e-15, "{dir:?}: {th:?}");
        assert!((th[2] - (-1.0 - shift)).abs() < 1e-15, "{dir:?}: {th:?}");
    }
    // Far away (ρ > ρ_max): the base values again.
    net.modulate(Direction::Left, 5.0, &gains).unwrap();
    assert_eq!(net.frequency(), 0.8);
    assert_eq!(net.target_amplitudes(), &a0[..]);
    assert!((net.target_phases()[1] - 2.3).abs() < 1e-15);
    // The rule acts on the base set by set_frequency / set_amplitudes.
    net.set_frequency(2.0).unwrap();
    net.set_amplitudes(&[1.0, 1.0, 1.0]).unwrap();
    net.modulate(Direction::Front, 0.0, &gains).unwrap();
    assert!((net.frequency() - 1.0).abs() < 1e-15);
    assert_eq!(net.target_amplitudes(), &[1.0 + 0.1, 1.0 - 0.2, 1.0 + 0.3]);
    // The coupling acts towards the modulated offsets.
    net.modulate(Direction::Left, 0.0, &gains).unwrap();
    for _ in 0..20_000 {
        net.step(1e-3).unwrap();
    }
    let ph = net.phase_angles();
    let d = crate::kinematics::wrap_pi(ph[1] - ph[0] - 2.3);
    assert!(d.abs() < 1e-6, "{d}");
    let d = crate::kinematics::wrap_pi(ph[2] - ph[0] + 1.3);
    assert!(d.abs() < 1e-6, "{d}");
}

#[test]
fn modulation_errors_name_the_gain_and_change_nothing() {
    let mut net = HopfNetwork::new(trio(), Integrator::Rk4).unwrap();
    let good = ModulationGains {
        k_amplitude: vec![0.0; 3],
        k_omega: 0.5,
        delta_phi: 0.1,
        rho_max: 1.0,
    };
    let cases: Vec<(f64, ModulationGains, &str)> = vec![
        (f64::NAN, good.clone(), "rho: must be finite, got NaN"),
        (
            0.5,
            ModulationGains {
                rho_max: 0.0,
                ..good.clone()
            },
            "rho_max: must be a finite number > 0, got 0",
        ),
        (
            0.5,
            ModulationGains {
                k_omega: f64::INFINITY,
                ..good.clone()
            },
            "k_omega: must be finite, got inf",
        ),
        (
            0.5,
            ModulationGains {
                delta_phi: f64::NAN,
                ..good.clone()
            },
            "delta_phi: must be finite, got NaN",
        ),
        (
            0.5,
            ModulationGains {
                k_amplitude: vec![0.0; 2],
                ..good.clone()
            },
            "k_amplitude: expected 3 values (one per oscillator), got 2",
        ),
        (
            0.5,
            ModulationGains {
                k_amplitude: vec![0.0, f64::NAN, 0.0],
                ..good.clone()
            },
            "k_amplitude: must be finite, got NaN",
        ),
        (
            0.0,
            ModulationGains {
                k_omega: 1.0,
                ..good.clone()
            },
            "k_omega: gives a frequency ≤ 0 (1 − k_ω·f(ρ) = 0)",
        ),
        (
            0.5,
            ModulationGains {
                k_omega: 3.0,
                ..good.clone()
            },
            "k_omega: gives a frequency ≤ 0 (1 − k_ω·f(ρ) = -0.5)",
        ),
    ];
    for (rho, gains, want) in cases {
        let e = net.modulate(Direction::Left, rho, &gains).unwrap_err();
        assert_eq!(e.to_string(), want);
        assert_eq!(net.frequency(), 0.8);
        assert_eq!(net.target_phases(), &[0.0, 2.0, -1.0]);
    }
    // Just above zero is still a frequency.
    let gains = ModulationGains {
        k_omega: 0.999,
        ..good
    };
    net.modulate(Direction::Front, 0.0, &gains).unwrap();
    assert!((net.frequency() - 0.8 * 0.001).abs() < 1e-15);
}

#[test]
fn proximity_is_the_clamped_linear_ramp() {
    for (rho, want) in [
        (0.0, 1.0),
        (0.25, 0.75),
        (1.0, 0.0),
        (1.5, 0.0),
        (-1.0, 1.0),
        (0.5, 0.5),
    ] {
        assert_eq!(proximity(rho, 1.0), want, "{rho}");
    }
    assert_eq!(proximity(1.0, 4.0), 0.75);
}

#[test]
fn the_step_guard_bounds_the_true_radius() {
    // One oscillator on its limit cycle (r = √μ = 1, no radial motion): an Euler
    // step only rotates, (1, 0) → (1, ω·dt), so r² = 1 + (ω·dt)². With ω·dt = 2
    // the radius more than doubles past √μ (r² = 5 > 4) and must be refused, even
    // though the step runs along y.
    let f = 1.0;
    let dt = 2.0 / (TAU * f);
    let mut net = HopfNetwork::new(single(1.0, 1.0, f), Integrator::Euler).unwrap();
    let e = net.step(dt).unwrap_err();
    assert!(
        matches!(e, CpgError::Diverged { argument: "dt", .. }),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        format!(
            "dt: the Euler integrator diverged at t = 0 s (an oscillator radius would more \
             than double past max(r, √μ), which the exact flow never does); dt = {dt} s \
             is too large for this network, use a smaller dt (the network is left where \
             it was)"
        )
    );
    assert_eq!(net.state(), &[[1.0, 0.0]]);
    assert_eq!(net.time(), 0.0);
    // ω·dt = 1.7: r² = 3.89 < 4, a step the guard lets through.
    net.step(1.7 / TAU).unwrap();
    let want = [1.0, 1.7];
    let s = net.state()[0];
    assert!((s[0] - want[0]).abs() < 1e-15 && (s[1] - want[1]).abs() < 1e-15);
    // Off the cycle the bound is the current radius, not √μ: from (0, 1) with
    // μ = 0.01 and a slow radial rate, a step to r² ≈ 3.9 < 4·r² is allowed
    // although it is far beyond 4μ.
    let mut net = HopfNetwork::new(single(0.01, 1e-3, 1.0), Integrator::Euler).unwrap();
    net.set_state(&[[0.0, 1.0]]).unwrap();
    net.step(1.7 / TAU).unwrap();
    let [x, y] = net.state()[0];
    assert!((x.hypot(y).powi(2) - 3.89).abs() < 1e-2, "{x} {y}");
    // ... and a step to r² ≈ 5 > 4·r² from (0, 1) is refused, while from (0, 2)
    // a step to r² ≈ 8 < 4·r² = 16 is allowed.
    net.set_state(&[[0.0, 1.0]]).unwrap();
    assert!(net.step(2.0 / TAU).is_err());
    assert_eq!(net.state(), &[[0.0, 1.0]]);
    net.set_state(&[[0.0, 2.0]]).unwrap();
    net.step(1.0 / TAU).unwrap();
    let [x, y] = net.state()[0];
    assert!((x.hypot(y).powi(2) - 8.0).abs() < 1e-1, "{x} {y}");
    // And the time in the message is the network's.
    let mut net = HopfNetwork::new(single(1.0, 1.0, f), Integrator::Rk4).unwrap();
    net.step(0.25).unwrap();
    let e = net.step(10.0).unwrap_err();
    assert!(
        e.reason()
            .starts_with("the Rk4 integrator diverged at t = 0.25 s"),
        "{e}"
    );
}

#[test]
fn spec_validation_names_each_field() {
    let base = trio();
    let with = |f: &dyn Fn(&mut NetworkSpec)| {
        let mut s = base.clone();
        f(&mut s);
        HopfNetwork::new(s, Integrator::Rk4)
            .unwrap_err()
            .to_string()
    };
    type Edit = Box<dyn Fn(&mut NetworkSpec)>;
    let cases: Vec<(Edit, &str)> = vec![
        (
            Box::new(|s| {
                s.oscillators.clear();
                s.coupling.clear();
            }),
            "oscillators: need at least one oscillator",
        ),
        (
            Box::new(|s| s.coupling.push(0.0)),
            "coupling: expected 3×3 = 9 values, got 10",
        ),
        (
            Box::new(|s| s.coupling[1] = -0.5),
            "coupling: every K_ij must be finite and ≥ 0, got -0.5",
        ),
        (
            Box::new(|s| s.alpha = 0.0),
            "alpha: must be a finite number > 0, got 0",
        ),
        (
            Box::new(|s| s.frequency = -1.0),
            "frequency: must be a finite number > 0, got -1",
        ),
        (
            Box::new(|s| s.switch_steepness = f64::NAN),
            "switch_steepness: must be a finite number > 0, got NaN",
        ),
        (
            Box::new(|s| s.amplitude_rate = f64::INFINITY),
            "amplitude_rate: must be a finite number > 0, got inf",
        ),
        (
            Box::new(|s| s.oscillators[2].mu = 0.0),
            "mu: must be a finite number > 0, got 0",
        ),
        (
            Box::new(|s| s.oscillators[1].duty = 0.0),
            "duty: must be in (0, 1), got 0",
        ),
        (
            Box::new(|s| s.oscillators[1].duty = 1.0),
            "duty: must be in (0, 1), got 1",
        ),
        (
            Box::new(|s| s.oscillators[1].duty = -0.5),
            "duty: must be in (0, 1), got -0.5",
        ),
        (
            Box::new(|s| s.oscillators[1].duty = 1.5),
            "duty: must be in (0, 1), got 1.5",
        ),
        (
            Box::new(|s| s.oscillators[1].duty = f64::NAN),
            "duty: must be in (0, 1), got NaN",
        ),
        (
            Box::new(|s| s.oscillators[0].leader = 3),
            "leader: index 3 out of range for 3 oscillators",
        ),
        (
            Box::new(|s| s.oscillators[0].amplitude = f64::NAN),
            "amplitudes: must be finite, got NaN",
        ),
        (
            Box::new(|s| s.oscillators[0].bias = f64::INFINITY),
            "bias: must be finite, got inf",
        ),
        (
            Box::new(|s| s.oscillators[0].stance_gain = f64::NAN),
            "stance_gain: must be finite, got NaN",
        ),
        (
            Box::new(|s| s.oscillators[0].stance_bias = f64::NEG_INFINITY),
            "stance_bias: must be finite, got -inf",
        ),
        (
            Box::new(|s| s.oscillators[0].phase = f64::NAN),
            "phase: must be finite, got NaN",
        ),
        (
            Box::new(|s| s.stance_of.push(3)),
            "stance_of: index 3 out of range for 3 oscillators",
        ),
        (
            Box::new(|s| s.left.push(7)),
            "stance_of: index 7 out of range for 3 oscillators",
        ),
        (
            Box::new(|s| s.right.push(3)),
            "stance_of: index 3 out of range for 3 oscillators",
        ),
    ];
    for (f, want) in cases {
        assert_eq!(with(&*f), want);
    }
    // The boundaries that are valid.
    let mut s = base.clone();
    s.oscillators[0].leader = 2;
    s.oscillators[1].duty = 1e-9;
    s.oscillators[2].duty = 1.0 - 1e-9;
    s.stance_of = vec![2];
    s.left = vec![2];
    s.right = vec![2];
    HopfNetwork::new(s, Integrator::Rk4).unwrap();
}

#[test]
fn offset_matrices_are_checked_for_shape_diagonal_and_finiteness() {
    let e = check_offsets(2, &[0.0; 3]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "offsets: expected an 2×2 matrix, got 3 values"
    );
    let e = check_offsets(2, &[0.0, 1.0, -1.0, f64::NAN]).unwrap_err();
    assert_eq!(e.to_string(), "offsets: must be finite, got NaN");
    let e = check_offsets(2, &[0.0, 1.0, -1.0, 0.5]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "offsets: diagonal must be 0, got offsets[1, 1] = 0.5"
    );
    // 2π on the diagonal is 0 modulo 2π; offsets differing by 2π are the same.
    assert_eq!(
        check_offsets(2, &[TAU, 1.0 + TAU, -1.0, 0.0]).unwrap(),
        vec![TAU, 1.0 + TAU]
    );
    let e = check_offsets(2, &[0.0, 1.0, -1.1, 0.0]).unwrap_err();
    assert!(
        e.reason()
            .starts_with("must be antisymmetric: offsets[0, 1] = 1 but offsets[1, 0] = -1.1"),
        "{e}"
    );
    // The implied phases are the first row.
    let th = [0.0, 0.4, -2.0];
    let mut m = vec![0.0; 9];
    for i in 0..3 {
        for j in 0..3 {
            m[i * 3 + j] = th[j] - th[i];
        }
    }
    assert_eq!(check_offsets(3, &m).unwrap(), th.to_vec());
    let mut net = HopfNetwork::new(trio(), Integrator::Rk4).unwrap();
    let e = net.set_phase_offsets(&m[..4]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "offsets: expected an 3×3 matrix, got 4 values"
    );
    assert_eq!(net.target_phases(), &[0.0, 2.0, -1.0]);
}

#[test]
fn state_accessors_and_seeded_starts() {
    let spec = trio();
    let mut net = HopfNetwork::new(spec.clone(), Integrator::Rk4).unwrap();
    assert_eq!(net.len(), 3);
    assert!(!net.is_empty());
    assert_eq!(net.names().collect::<Vec<_>>(), vec!["a", "b", "c"]);
    assert_eq!(net.spec(), &spec);
    assert_eq!(net.time(), 0.0);
    assert_eq!(net.frequency(), 0.8);
    // Started on the limit cycle at the desired phases.
    for (s, o) in net.state().iter().zip(&spec.oscillators) {
        let r = o.mu.sqrt();
        assert!((s[0] - r * o.phase.cos()).abs() < 1e-15);
        assert!((s[1] - r * o.phase.sin()).abs() < 1e-15);
    }
    let ph = net.phase_angles();
    for (p, o) in ph.iter().zip(&spec.oscillators) {
        assert!((p - o.phase).abs() < 1e-15);
    }
    assert_eq!(net.amplitudes(), &[0.5, 0.5, 0.5]);
    assert_eq!(net.biases(), &[0.1, 0.1, 0.1]);
    net.randomize(9);
    let a = net.state().to_vec();
    for (s, o) in a.iter().zip(&spec.oscillators) {
        let r = s[0].hypot(s[1]) / o.mu.sqrt();
        assert!((0.1..=2.0).contains(&r), "{r}");
    }
    net.randomize(9);
    assert_eq!(net.state(), &a[..]);
    net.randomize(10);
    assert_ne!(net.state(), &a[..]);
    // Radii spread over [0.1, 2]·√μ and phases over the circle across seeds.
    let (mut lo, mut hi) = (f64::MAX, 0.0f64);
    let mut quadrants = [false; 4];
    for seed in 0..200 {
        net.randomize(seed);
        for (s, o) in net.state().iter().zip(&spec.oscillators) {
            let r = s[0].hypot(s[1]) / o.mu.sqrt();
            lo = lo.min(r);
            hi = hi.max(r);
            let q = (s[1].atan2(s[0]).rem_euclid(TAU) / (PI / 2.0)) as usize;
            quadrants[q.min(3)] = true;
        }
    }
    assert!(lo < 0.15 && hi > 1.95, "{lo} {hi}");
    assert_eq!(quadrants, [true; 4]);
    let e = net.set_state(&[[0.0; 2]; 2]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "state: expected 3 values (one per oscillator), got 2"
    );
    let e = net
        .set_state(&[[0.0, 1.0], [f64::INFINITY, 0.0], [0.0; 2]])
        .unwrap_err();
    assert_eq!(e.to_string(), "state: must be finite");
    assert!(matches!(e, CpgError::InvalidInput { .. }));
    assert_eq!(HopfNetwork::gecko().len(), 11);
}

#[test]
fn memory_bytes_counts_every_buffer() {
    // n oscillators: 18 f64 buffers of n, 7 of n pairs, rows n + 1, the leader
    // indices, the edges (3 words each) and the spec's vectors and names.
    let net = HopfNetwork::new(trio(), Integrator::Rk4).unwrap();
    let n = 3;
    let spec = trio();
    let edges = spec.coupling.iter().filter(|&&k| k != 0.0).count();
    let names: usize = spec.oscillators.iter().map(|o| o.name.len()).sum();
    let spec_bytes = n * std::mem::size_of::<OscillatorSpec>()
        + names
        + 8 * (n * n + spec.stance_of.len() + spec.left.len() + spec.right.len());
    let want = std::mem::size_of::<HopfNetwork>()
        + spec_bytes
        + 18 * n * 8
        + 7 * n * 16
        + (n + 1) * 8
        + edges * 24
        + n * 8;
    assert_eq!(net.memory_bytes(), want);
}

#[test]
fn the_gecko_preset_is_the_documented_network() {
    let deg = PI / 180.0;
    let spec = NetworkSpec::gecko();
    let names: Vec<String> = spec.oscillators.iter().map(|o| o.name.clone()).collect();
    assert_eq!(
        names,
        [
            "LF_shoulder",
            "LF_knee",
            "RF_shoulder",
            "RF_knee",
            "LH_shoulder",
            "LH_knee",
            "RH_shoulder",
            "RH_knee",
            "spine1",
            "spine2",
            "spine3",
        ]
    );
    assert_eq!(GECKO_LEGS, ["LF", "RF", "LH", "RH"]);
    // Diagonal gait: LF and RH at 0, RF and LH at π.
    let leg_phase = [0.0, PI, PI, 0.0];
    for leg in 0..4 {
        let (sh, kn) = (&spec.oscillators[2 * leg], &spec.oscillators[2 * leg + 1]);
        assert_eq!((sh.mu, sh.duty, sh.leader), (1.0, 0.5, 2 * leg + 1));
        assert!((sh.amplitude - 30.0 * deg).abs() < 1e-15);
        assert!((sh.bias - 30.0 * deg).abs() < 1e-15);
        assert_eq!((sh.stance_gain, sh.stance_bias), (1.0, sh.bias));
        assert!((sh.phase - (leg_phase[leg] - 0.4 * PI)).abs() < 1e-15);
        assert_eq!((kn.mu, kn.duty, kn.leader), (1.0, GECKO_DUTY, 2 * leg + 1));
        assert!((kn.amplitude - 15.0 * deg).abs() < 1e-15);
        assert!((kn.bias - 15.0 * deg).abs() < 1e-15);
        assert!((kn.stance_gain - 2.0 / 3.0).abs() < 1e-15);
        assert!((kn.stance_bias - 50.0 * deg).abs() < 1e-15);
        assert_eq!(kn.phase, leg_phase[leg]);
    }
    for (k, amp) in [15.0, 10.0, 8.0].into_iter().enumerate() {
        let s = &spec.oscillators[8 + k];
        assert_eq!((s.mu, s.duty, s.leader), (1.0, 0.5, 8 + k));
        assert!((s.amplitude - amp * deg).abs() < 1e-15);
        assert_eq!((s.bias, s.stance_gain, s.stance_bias), (0.0, 1.0, 0.0));
        assert_eq!(s.phase, -(k as f64) * PI / 2.0);
    }
    let n = 11;
    let mut k = vec![0.0; n * n];
    for i in [1, 3, 5, 7] {
        for j in [1, 3, 5, 7] {
            if i != j {
                k[i * n + j] = 1.0;
            }
        }
        k[(i - 1) * n + i] = 4.0;
        for s in 8..11 {
            k[s * n + i] = 2.0;
        }
    }
    for (a, b) in [(8, 9), (9, 10)] {
        k[a * n + b] = 2.0;
        k[b * n + a] = 2.0;
    }
    assert_eq!(spec.coupling, k);
    assert_eq!(
        (
            spec.alpha,
            spec.frequency,
            spec.switch_steepness,
            spec.amplitude_rate
        ),
        (10.0, 1.0, 20.0, 20.0)
    );
    assert_eq!(spec.stance_of, vec![1, 3, 5, 7]);
    assert_eq!(spec.left, vec![0, 1, 4, 5]);
    assert_eq!(spec.right, vec![2, 3, 6, 7]);
    let g = ModulationGains::gecko();
    let mut ka = vec![0.0; 11];
    ka[8] = 10.0 * deg;
    ka[9] = 6.0 * deg;
    ka[10] = 4.0 * deg;
    assert_eq!(g.k_amplitude, ka);
    assert_eq!((g.k_omega, g.delta_phi, g.rho_max), (0.5, PI / 6.0, 1.0));
    let net = HopfNetwork::gecko();
    assert_eq!(net.spec(), &spec);
    assert_eq!(net.integrator(), Integrator::Rk4);
}

#[test]
fn the_gecko_knee_swings_0_to_30_and_supports_40_to_60_degrees() {
    let deg = PI / 180.0;
    let mut net = HopfNetwork::gecko();
    let (mut swing, mut stance) = ((f64::MAX, f64::MIN), (f64::MAX, f64::MIN));
    let (mut steps, mut in_stance) = (0, 0);
    for _ in 0..2000 {
        net.step(1e-3).unwrap();
    }
    for _ in 0..1000 {
        net.step(1e-3).unwrap();
        let q = net.joint_angles()[1] / deg;
        steps += 1;
        if net.stance()[0] {
            in_stance += 1;
        }
        // Away from the switches (|ỹ| > 0.3) one mapping holds to within 0.3 %.
        let y = net.warped(1)[1];
        if y < -0.3 {
            stance = (stance.0.min(q), stance.1.max(q));
        } else if y > 0.3 {
            swing = (swing.0.min(q), swing.1.max(q));
        }
    }
    // Stance 60 % of the 1 s cycle.
    assert!(
        (in_stance as f64 / steps as f64 - 0.6).abs() < 0.005,
        "{in_stance}"
    );
    assert!(
        swing.0 > -0.5 && swing.0 < 1.0 && swing.1 > 28.0 && swing.1 < 30.5,
        "{swing:?}"
    );
    assert!(
        stance.0 > 39.5 && stance.0 < 41.0 && stance.1 > 59.0 && stance.1 < 60.5,
        "{stance:?}"
    );
}

#[test]
fn restored_networks_need_a_positive_frequency_and_a_finite_time() {
    let mut net = HopfNetwork::new(trio(), Integrator::Rk4).unwrap();
    net.step(0.01).unwrap();
    let bytes = net.snapshot();
    // The state (3 pairs, length-prefixed), then frequency and base frequency.
    let mut pattern = 6u64.to_le_bytes().to_vec();
    for v in net.state().as_flattened() {
        pattern.extend_from_slice(&v.to_bits().to_le_bytes());
    }
    let at = bytes
        .windows(pattern.len())
        .position(|s| s == pattern)
        .unwrap()
        + pattern.len();
    assert_eq!(bytes[at..at + 8], 0.8f64.to_bits().to_le_bytes());
    for (offset, name) in [(0, "frequency"), (8, "base_frequency")] {
        for bad in [0.0, -1.0, f64::NAN] {
            let mut b = bytes.clone();
            b[at + offset..at + offset + 8].copy_from_slice(&bad.to_bits().to_le_bytes());
            let e = HopfNetwork::from_snapshot(&b).unwrap_err();
            assert_eq!(e.argument(), "state");
            assert!(
                e.reason()
                    .contains(&format!("{name}: must be a finite number > 0")),
                "{e}"
            );
        }
    }
    // The time is the last field.
    let mut b = bytes.clone();
    let n = b.len();
    b[n - 8..].copy_from_slice(&f64::INFINITY.to_bits().to_le_bytes());
    let e = HopfNetwork::from_snapshot(&b).unwrap_err();
    assert!(e.reason().contains("time"), "{e}");
    let back = HopfNetwork::from_snapshot(&bytes).unwrap();
    assert_eq!((back.frequency(), back.time()), (0.8, net.time()));
}

#[test]
fn a_settled_filter_lands_exactly_on_its_target() {
    // At λ = 20 s⁻¹ and dt = 1 ms these targets settle within 2 s (0.3 and 0.0; some
    // others stay a few ulps off, with a rate too small to move them).
    let mut net = HopfNetwork::gecko();
    let mut a = vec![0.3; 11];
    a[4] = 0.0;
    net.set_amplitudes(&a).unwrap();
    for _ in 0..2500 {
        net.step(1e-3).unwrap();
    }
    for (i, (&got, &want)) in net.amplitudes().iter().zip(&a).enumerate() {
        assert_eq!(got.to_bits(), want.to_bits(), "{i}: {got}");
    }
}

#[test]
fn seeded_starts_use_splitmix64() {
    // The published SplitMix64 sequence for seed 0 (Vigna's splitmix64.c).
    let mut rng = crate::hopf::SplitMix64(0);
    let want = [
        0xe220_a839_7b1d_cdaf,
        0x6e78_9e6a_a1b9_65f4,
        0x06c4_5d18_8009_454f,
        0xf88b_b8a8_724c_81ec,
    ];
    assert_eq!(want.map(|_| rng.next_u64()), want);
    // randomize: per oscillator a phase 2π·u and a radius (0.1 + 1.9·u')·√μ,
    // u = (next >> 11)·2⁻⁵³.
    let unit = |x: u64| (x >> 11) as f64 / (1u64 << 53) as f64;
    let mut net = HopfNetwork::new(trio(), Integrator::Rk4).unwrap();
    net.randomize(0);
    let (phi, r) = (TAU * unit(want[0]), (0.1 + 1.9 * unit(want[1])) * 1.0);
    let s = net.state()[0];
    assert!((s[0] - r * phi.cos()).abs() < 1e-15 && (s[1] - r * phi.sin()).abs() < 1e-15);
    let phi = TAU * unit(want[2]);
    let s = net.state()[1];
    assert!((s[1].atan2(s[0]).rem_euclid(TAU) - phi).abs() < 1e-12);
    // Oscillator 1 has μ = 2: its radius scales with √2.
    let r = (0.1 + 1.9 * unit(want[3])) * 2f64.sqrt();
    assert!((s[0].hypot(s[1]) - r).abs() < 1e-15, "{s:?}");
}

#[test]
fn the_coupling_diagonal_is_ignored() {
    // K_ii would couple an oscillator to itself at offset 0: no term at all.
    let mut with_diag = HopfNetwork::new(trio(), Integrator::Rk4).unwrap();
    let mut k = trio().coupling;
    k[0] = 5.0;
    k[4] = 0.5;
    k[8] = 3.0;
    with_diag.set_coupling(&k).unwrap();
    let mut plain = HopfNetwork::new(trio(), Integrator::Rk4).unwrap();
    with_diag.randomize(2);
    plain.randomize(2);
    for _ in 0..300 {
        with_diag.step(1e-3).unwrap();
        plain.step(1e-3).unwrap();
    }
    assert_eq!(with_diag.state(), plain.state());
    assert_eq!(with_diag.spec().coupling, k);
}
