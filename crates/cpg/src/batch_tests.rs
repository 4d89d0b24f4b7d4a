//! Leg kinematics against the closed forms of the module docs, and the batches
//! against their members stepped one by one.

use std::f64::consts::{FRAC_PI_4, PI};

use crate::batch::{GaitBatch, HopfBatch};
use crate::error::CpgError;
use crate::gait::HexapodGait;
use crate::hopf::HopfNetwork;
use crate::kinematics::{wrap_pi, HexapodGeometry, LEGS, LEG_NAMES};

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[test]
fn the_default_geometry_is_the_documented_crawler() {
    let g = HexapodGeometry::default();
    assert_eq!((g.coxa, g.femur, g.tibia), (0.052, 0.066, 0.132));
    assert_eq!(LEG_NAMES, ["L1", "L2", "L3", "R1", "R2", "R3"]);
    let mounts = [
        [0.12, 0.06, 0.0],
        [0.0, 0.10, 0.0],
        [-0.12, 0.06, 0.0],
        [0.12, -0.06, 0.0],
        [0.0, -0.10, 0.0],
        [-0.12, -0.06, 0.0],
    ];
    assert_eq!(g.mounts, mounts);
    let yaw = [1.0, 2.0, 3.0, -1.0, -2.0, -3.0].map(|k| k * FRAC_PI_4);
    assert_eq!(g.mount_yaw, yaw);
    for i in 0..LEGS {
        // 130 mm out along the mount direction, 90 mm down.
        let n = g.neutral[i];
        let want = [
            mounts[i][0] + 0.13 * yaw[i].cos(),
            mounts[i][1] + 0.13 * yaw[i].sin(),
            -0.09,
        ];
        assert!(dist(n, want) < 1e-15, "{i}");
    }
    g.validate().unwrap();
}

#[test]
fn forward_kinematics_is_the_documented_chain() {
    let g = HexapodGeometry::default();
    for leg in 0..LEGS {
        let m = g.mounts[leg];
        let psi = g.mount_yaw[leg];
        // Stretched out: the whole leg along the mount direction.
        let f = g.forward(leg, [0.0; 3]);
        let l = 0.052 + 0.066 + 0.132;
        assert!(dist(f, [m[0] + l * psi.cos(), m[1] + l * psi.sin(), m[2]]) < 1e-15);
        // Femur straight up and the tibia folded straight down: ρ = L1, z = L2 − L3.
        let f = g.forward(leg, [0.0, PI / 2.0, -PI]);
        let want = [
            m[0] + 0.052 * psi.cos(),
            m[1] + 0.052 * psi.sin(),
            0.066 - 0.132,
        ];
        assert!(dist(f, want) < 1e-15, "{f:?} vs {want:?}");
        // Coxa yawed by q1 turns the whole leg about z.
        let q = [0.3, -0.4, -1.1];
        let rho = 0.052 + 0.066 * (-0.4f64).cos() + 0.132 * (-1.5f64).cos();
        let z = 0.066 * (-0.4f64).sin() + 0.132 * (-1.5f64).sin();
        let a = psi + 0.3;
        let want = [m[0] + rho * a.cos(), m[1] + rho * a.sin(), m[2] + z];
        assert!(dist(g.forward(leg, q), want) < 1e-15);
    }
}

#[test]
fn unreachable_targets_clamp_onto_the_reachable_shell() {
    let g = HexapodGeometry::default();
    let (d_max, d_min) = (0.066 + 0.132, 0.132 - 0.066);
    for leg in 0..LEGS {
        let m = g.mounts[leg];
        let psi = g.mount_yaw[leg];
        let out = [psi.cos(), psi.sin()];
        // The femur joint, L1 out from the mount along ψ at q1 = 0.
        let hip = [m[0] + 0.052 * out[0], m[1] + 0.052 * out[1], m[2]];
        for (reach, want, clamped) in [
            (0.5, d_max, true),
            (d_max - 1e-3, d_max - 1e-3, false),
            (0.03, d_min, true),
            (d_min + 1e-3, d_min + 1e-3, false),
        ] {
            // Straight out and 30° down from the femur joint.
            let (c, s) = ((-PI / 6.0).cos(), (-PI / 6.0).sin());
            let target = [
                hip[0] + reach * c * out[0],
                hip[1] + reach * c * out[1],
                hip[2] + reach * s,
            ];
            let (q, was) = g.inverse(leg, target);
            assert_eq!(was, clamped, "leg {leg} reach {reach}");
            assert!(q[0].abs() < 1e-12 && q[2] <= 0.0, "{q:?}");
            let f = g.forward(leg, q);
            assert!(
                (dist(f, hip) - want).abs() < 1e-12,
                "leg {leg} reach {reach}"
            );
            // Along the same direction from the femur joint.
            let along = [
                hip[0] + want * c * out[0],
                hip[1] + want * c * out[1],
                hip[2] + want * s,
            ];
            assert!(dist(f, along) < 1e-12, "{f:?} vs {along:?}");
        }
        // A target right above the coxa joint keeps the mount direction (q1 = 0).
        let (q, _) = g.inverse(leg, [m[0], m[1], m[2] + 0.1]);
        assert_eq!(q[0], 0.0);
        // A target exactly at the femur joint is clamped to the minimum reach, level.
        let (q, was) = g.inverse(leg, hip);
        assert!(was);
        let f = g.forward(leg, q);
        assert!((dist(f, hip) - d_min).abs() < 1e-12);
        assert!((f[2] - hip[2]).abs() < 1e-12);
        // Non-finite targets give q = 0, flagged.
        for bad in [
            [f64::NAN, 0.0, 0.0],
            [0.0, f64::INFINITY, 0.0],
            [0.0, 0.0, f64::NAN],
        ] {
            assert_eq!(g.inverse(leg, bad), ([0.0; 3], true));
        }
    }
}

#[test]
fn angles_wrap_to_the_half_open_interval() {
    for (a, want) in [
        (0.0, 0.0),
        (PI, PI),
        (-PI, PI),
        (3.0 * PI, PI),
        (1.0, 1.0),
        (-1.0, -1.0),
        (2.0 * PI + 0.5, 0.5),
        (-2.0 * PI - 0.5, -0.5),
    ] {
        assert!((wrap_pi(a) - want).abs() < 1e-12, "{a}: {}", wrap_pi(a));
        assert!(wrap_pi(a) > -PI && wrap_pi(a) <= PI);
    }
}

#[test]
fn angles_a_turn_below_the_interval_wrap_to_the_bit() {
    // For a in [−5π/2, −4] each step of the wrap is exact in f64 (a + π, the turn
    // that rem_euclid adds and the final − π), and so is a + 2π itself.
    for a in [-7.8, -7.5, -6.7, -6.3, -5.7, -5.3, -4.9] {
        assert_eq!(wrap_pi(a), a + 2.0 * PI, "{a}");
    }
}

#[test]
fn geometry_validation_names_the_field() {
    let bad = |f: &dyn Fn(&mut HexapodGeometry)| {
        let mut g = HexapodGeometry::default();
        f(&mut g);
        g.validate().unwrap_err().to_string()
    };
    assert_eq!(
        bad(&|g| g.coxa = 0.0),
        "coxa: must be a finite number > 0, got 0"
    );
    assert_eq!(
        bad(&|g| g.femur = f64::NAN),
        "femur: must be a finite number > 0, got NaN"
    );
    assert_eq!(
        bad(&|g| g.tibia = -1.0),
        "tibia: must be a finite number > 0, got -1"
    );
    let msg = "geometry: mounts, mount_yaw and neutral must be finite";
    assert_eq!(bad(&|g| g.mounts[2][0] = f64::NAN), msg);
    assert_eq!(bad(&|g| g.mount_yaw[5] = f64::INFINITY), msg);
    assert_eq!(bad(&|g| g.neutral[0][2] = f64::NEG_INFINITY), msg);
    let g = HexapodGeometry::default();
    assert_eq!(HexapodGeometry::from_snapshot(&g.snapshot()).unwrap(), g);
}

#[test]
fn a_gait_batch_steps_each_member_like_a_single_gait() {
    let template = HexapodGait::new(6).unwrap();
    let mut batch = GaitBatch::new(template.clone(), 3).unwrap();
    assert_eq!((batch.len(), batch.is_empty()), (3, false));
    batch.gaits_mut()[2].set_period(4).unwrap();
    let mut singles = vec![template.clone(), template.clone(), template];
    singles[2].set_period(4).unwrap();
    let turns = [10_000.0, 400.0, -300.0];
    for _ in 0..50 {
        batch.step(&turns).unwrap();
        for (g, &t) in singles.iter_mut().zip(&turns) {
            g.step(t).unwrap();
        }
    }
    assert_eq!(batch.gaits().len(), 3);
    for (b, s) in batch.gaits().iter().zip(&singles) {
        assert_eq!(b.ticks(), 50);
        assert_eq!(b.joint_angles(), s.joint_angles());
        assert_eq!(b.turn(), s.turn());
        assert_eq!(b.period(), s.period());
    }
    let e = batch.step(&turns[..2]).unwrap_err();
    assert_eq!(e.to_string(), "turn: expected 3 values, got 2");
    let e = batch.step(&[0.0, f64::NAN, 0.0]).unwrap_err();
    assert_eq!(e.to_string(), "turn: must be finite, got NaN");
    assert!(batch.gaits().iter().all(|g| g.ticks() == 50));
    let e = GaitBatch::new(HexapodGait::new(6).unwrap(), 0).unwrap_err();
    assert_eq!(e.to_string(), "n: must be ≥ 1");
    let e = GaitBatch::new(HexapodGait::new(6).unwrap(), usize::MAX / 16).unwrap_err();
    assert_eq!(e.argument(), "n");
    assert!(e.reason().ends_with("more than can be allocated"), "{e}");
}

#[test]
fn a_hopf_batch_steps_each_member_like_a_single_network() {
    let mut batch = HopfBatch::new(HopfNetwork::gecko(), 3).unwrap();
    assert_eq!((batch.len(), batch.is_empty()), (3, false));
    batch.randomize(40);
    // Member k is seeded with seed + k.
    let mut singles: Vec<HopfNetwork> = (0..3)
        .map(|k| {
            let mut n = HopfNetwork::gecko();
            n.randomize(40 + k);
            n
        })
        .collect();
    assert_eq!(batch.networks().len(), 3);
    for (b, s) in batch.networks().iter().zip(&singles) {
        assert_eq!(b.state(), s.state());
    }
    batch.networks_mut()[1].set_frequency(2.0).unwrap();
    singles[1].set_frequency(2.0).unwrap();
    for _ in 0..100 {
        batch.step(1e-3).unwrap();
        for s in &mut singles {
            s.step(1e-3).unwrap();
        }
    }
    for (b, s) in batch.networks().iter().zip(&singles) {
        assert_eq!(b.state(), s.state());
        assert_eq!(b.time(), s.time());
        assert_eq!(b.amplitudes(), s.amplitudes());
    }
    let e = batch.step(f64::NAN).unwrap_err();
    assert!(matches!(
        e,
        CpgError::InvalidArgument { argument: "dt", .. }
    ));
    let e = HopfBatch::new(HopfNetwork::gecko(), 0).unwrap_err();
    assert_eq!(e.to_string(), "n: must be ≥ 1");
    let e = HopfBatch::new(HopfNetwork::gecko(), usize::MAX / 64).unwrap_err();
    assert_eq!(e.argument(), "n");
    assert!(e.reason().ends_with("more than can be allocated"), "{e}");
}

#[test]
fn the_reach_limits_themselves_are_reachable() {
    // Lengths exact in binary: reach from the femur joint is [0.25, 0.75] m.
    let mut g = HexapodGeometry::default();
    (g.coxa, g.femur, g.tibia) = (0.125, 0.25, 0.5);
    g.mounts[0] = [0.0, 0.0, 0.0];
    g.mount_yaw[0] = 0.0;
    for reach in [0.25, 0.75] {
        let (q, clamped) = g.inverse(0, [0.125 + reach, 0.0, 0.0]);
        assert!(!clamped, "{reach}");
        assert!(dist(g.forward(0, q), [0.125 + reach, 0.0, 0.0]) < 1e-12);
    }
    for reach in [0.25 - 1e-9, 0.75 + 1e-9] {
        assert!(g.inverse(0, [0.125 + reach, 0.0, 0.0]).1, "{reach}");
    }
}

/// Leg 0 with lengths exact in binary, mounted at the origin with yaw `yaw`.
fn exact_leg(yaw: f64) -> HexapodGeometry {
    let mut g = HexapodGeometry::default();
    (g.coxa, g.femur, g.tibia) = (0.125, 0.25, 0.5);
    g.mounts[0] = [0.0, 0.0, 0.0];
    g.mount_yaw[0] = yaw;
    g
}

#[test]
fn a_target_1e_minus_12_off_the_coxa_axis_keeps_the_mount_direction() {
    // 1e-12 m horizontally from the coxa joint (1e-12² = 1e-24 and its root are
    // exact) has no direction of its own: q1 = 0.
    let g = exact_leg(1.0);
    let (q, clamped) = g.inverse(0, [1e-12, 0.0, -0.4]);
    assert_eq!(q[0], 0.0);
    assert!(!clamped);
}

#[test]
fn a_target_1e_minus_12_from_the_femur_joint_is_clamped_level_along_the_coxa() {
    // The femur joint is at (0.125, 0, 0); 1e-12 m above it has no direction of
    // its own, so it goes to the minimum reach 0.5 − 0.25 straight out and level.
    let g = exact_leg(0.0);
    let (q, clamped) = g.inverse(0, [0.125, 0.0, 1e-12]);
    assert!(clamped);
    let f = g.forward(0, q);
    assert!(dist(f, [0.375, 0.0, 0.0]) < 1e-12, "{f:?}");
}

#[test]
fn a_raised_mount_reaches_from_its_own_height() {
    // Mount 0.25 m up: a target at that height 0.125 + 0.75 m out is the leg
    // stretched level (q = 0), within reach.
    let mut g = exact_leg(0.0);
    g.mounts[0] = [0.0, 0.0, 0.25];
    let (q, clamped) = g.inverse(0, [0.875, 0.0, 0.25]);
    assert!(!clamped);
    assert!(q.iter().all(|a| a.abs() < 1e-12), "{q:?}");
    // Straight below the femur joint by the minimum reach 0.25 (the tibia folded
    // back onto the femur), within reach too.
    let (q, clamped) = g.inverse(0, [0.125, 0.0, 0.0]);
    assert!(!clamped);
    assert!(dist(g.forward(0, q), [0.125, 0.0, 0.0]) < 1e-12, "{q:?}");
}
