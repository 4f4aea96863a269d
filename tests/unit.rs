//! The unit tests of the library's modules, kept outside `src/` so that `cargo test --release`
//! compiles the crate once (no second, `cfg(test)` build of the library): each module below
//! tests the module of the same path in `src/` through its public interface.

/// `src/portable_math.rs`
mod portable_math {
    use crane_fmu::portable_math::PortableMath;

    #[test]
    fn libm_agrees_with_the_platform_to_an_ulp_or_two() {
        for k in 0..200 {
            let x = -7.0 + 0.0731 * k as f64;
            let ulps = |a: f64, b: f64| ((a - b).abs() / (f64::EPSILON * a.abs().max(b.abs()).max(1e-300))).round();
            assert!(ulps(x.libm_sin(), x.sin()) <= 2.0 && ulps(x.libm_cos(), x.cos()) <= 2.0, "{}", x);
            assert!(ulps(x.libm_atan2(1.3), x.atan2(1.3)) <= 2.0 && ulps(x.libm_tanh(), x.tanh()) <= 2.0, "{}", x);
            assert!(ulps(x.libm_exp(), x.exp()) <= 2.0 && ulps(x.abs().libm_powf(1.7), x.abs().powf(1.7)) <= 2.0, "{}", x);
            let (s, c) = x.libm_sin_cos();
            assert_eq!((s, c), (x.libm_sin(), x.libm_cos()));
        }
    }
}

/// `src/components/timoshenko_beam.rs`
mod timoshenko_beam {
    use crane_fmu::components::timoshenko_beam::*;

    fn boom(n: usize) -> Cantilever {
        let e = 1.08e11;
        let s = BeamSection { youngs_modulus: e, shear_modulus: e / 2.6, second_moment: 0.0665, shear_area: 0.0032, mass_per_length: 550.0 };
        Cantilever::new(s, 96.0, n, 1.5, 10.5 / 96.0)
    }

    #[test]
    fn tip_deflection_is_nodally_exact_and_rigid_mode_is_consistent() {
        for n in [1, 3, 8] {
            let c = boom(n);
            let ch = BandCholesky::new(&c.stiffness).unwrap();
            let mut x = vec![0.0; c.dofs()];
            x[c.tip()] = 1.0;
            ch.solve(&mut x);
            let w = x[c.tip()];
            assert!((w / c.analytic_tip_flexibility() - 1.0).abs() < 1e-10, "{} vs {}", w, c.analytic_tip_flexibility());
            // mass times rigid mode = coupling (the rigid mode is in the interpolation) only up
            // to the clamped node's share, so check the total mass and the slew inertia.
            let r1 = 1.5;
            let r2 = 1.5 + 10.5;
            let j = 550.0 * 96.0 * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0;
            assert!((c.slew_inertia / j - 1.0).abs() < 1e-12, "{} vs {}", c.slew_inertia, j);
        }
    }

    #[test]
    fn geometric_stiffness_gives_the_beam_column_tip_deflection() {
        // Cantilever under axial compression P and a lateral tip force F (shear rigid):
        // w = F (tan kL − kL)/(P k), k = sqrt(P/EI).
        let e = 1.08e11;
        let s = BeamSection { youngs_modulus: e, shear_modulus: 1e20, second_moment: 0.0665, shear_area: 1.0, mass_per_length: 550.0 };
        let p = 1.0e6;
        let k = (p / (e * 0.0665)).sqrt();
        let hand = (((k * 96.0).tan() - k * 96.0) / (p * k)) * 1.0;
        let mut prev = 0.0;
        for n in [4, 8, 16] {
            let mut c = Cantilever::new(s, 96.0, n, 1.5, 0.1);
            c.add_geometric_stiffness(&vec![p; n], 0.0);
            let ch = BandCholesky::new(&c.stiffness).unwrap();
            let mut x = vec![0.0; c.dofs()];
            x[c.tip()] = 1.0;
            ch.solve(&mut x);
            let w = x[c.tip()];
            assert!((w / hand - 1.0).abs() < 0.01, "n = {}: {} vs {}", n, w, hand);
            assert!((w - hand).abs() <= (prev - hand).abs() + 1e-15 || n == 4, "converges");
            prev = w;
        }
        // softer than without the axial force
        assert!(hand > 96f64.powi(3) / (3.0 * e * 0.0665) * 1.5);
    }

    #[test]
    fn band_cholesky_solves_the_mass_matrix() {
        let c = boom(5);
        let n = c.dofs();
        let x0: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut b = vec![0.0; n];
        c.mass.mul_into(&x0, &mut b);
        let ch = BandCholesky::new(&c.mass).unwrap();
        ch.solve(&mut b);
        for i in 0..n {
            assert!((b[i] - x0[i]).abs() < 1e-9);
        }
        assert!((c.mass.quad(&x0, &x0) - { let mut y = vec![0.0; n]; c.mass.mul_into(&x0, &mut y); x0.iter().zip(&y).map(|(a, b)| a * b).sum::<f64>() }).abs() < 1e-6);
    }

    #[test]
    fn band_kernels_match_dense_algebra_for_small_and_large_bands() {
        // 1 element (n = 2 < band) takes only the boundary paths, 6 elements both
        for el in [1, 2, 6] {
            let c = boom(el);
            let n = c.dofs();
            let dense = |a: &BandMatrix, x: &[f64], i: usize| -> f64 { (0..n).map(|j| a.get(i, j) * x[j]).sum() };
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
            let z: Vec<f64> = (0..n).map(|i| (i as f64 * 1.9).cos()).collect();
            let (mut y1, mut y2, mut y3, mut y4) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            c.mass.mul_into2(&x, &mut y1, &z, &mut y2);
            BandMatrix::mul_pair_into(&c.stiffness, &c.mass, &x, &mut y3, &mut y4);
            let (mut s1, mut s2) = (vec![0.0; n], vec![0.0; n]);
            c.mass.mul_into(&x, &mut s1);
            c.mass.mul_into(&z, &mut s2);
            assert_eq!((&y1, &y2), (&s1, &s2), "fused = single products, bit for bit");
            assert_eq!(&y4, &s1);
            for i in 0..n {
                let (m, k) = (dense(&c.mass, &x, i), dense(&c.stiffness, &x, i));
                assert!((y1[i] - m).abs() <= 1e-12 * m.abs().max(1.0) && (y3[i] - k).abs() <= 1e-9 * k.abs().max(1.0), "{} elements, row {}", el, i);
            }
            let (q1, q2) = c.mass.quad2(&x, &z, &z, &z);
            assert_eq!((q1, q2), (c.mass.quad(&x, &z), c.mass.quad(&z, &z)));
            let qd: f64 = x.iter().zip(&s2).map(|(a, b)| a * b).sum();
            assert!((q1 - qd).abs() < 1e-9 * qd.abs().max(1.0));
            let ch = BandCholesky::new(&c.stiffness).unwrap();
            let mut b = y3.clone();
            ch.solve(&mut b);
            for i in 0..n {
                assert!((b[i] - x[i]).abs() < 1e-8, "{} elements: {} vs {}", el, b[i], x[i]);
            }
        }
    }
}

/// `src/components/tlm_interface.rs`
mod tlm_interface {
    use crane_fmu::components::tlm_interface::*;

    #[test]
    fn steady_motion_passes_force_and_velocity_unchanged() {
        let l = TlmLine { impedance: 3e6 };
        let (f, v, rf) = (2.9e5, 0.008, 1.5e5);
        let a = l.wave_from_drive(f, v);
        assert!((l.mechanics_force(a, v) - f).abs() < 1e-9 * f);
        let b = l.wave_from_mechanics(f, v);
        // the drive's piston with chamber force F + r_f v against the wave b moves at v
        let vd = l.drive_velocity(f + rf * v, rf, b);
        assert!((vd - v).abs() < 1e-12);
        assert!((b + l.impedance * vd - f).abs() < 1e-9 * f);
    }

    #[test]
    fn power_balance_is_the_change_of_the_waves_in_flight() {
        let l = TlmLine { impedance: 2e6 };
        let (fd, vd, fm, vm) = (3.1e5, 0.011, 2.7e5, 0.004);
        let (a_old, b_old) = (l.wave_from_drive(fd, vd), l.wave_from_mechanics(fm, vm));
        // the other ends receive the old waves
        let fd2_c = b_old; // c_d
        let vd2 = 0.009;
        let fd2 = fd2_c + l.impedance * vd2;
        let vm2 = 0.006;
        let fm2 = l.mechanics_force(a_old, vm2);
        let a_new = l.wave_from_drive(fd2, vd2);
        let b_new = l.wave_from_mechanics(fm2, vm2);
        let lhs = fd2 * vd2 - fm2 * vm2;
        let rhs = (a_new * a_new - a_old * a_old + b_new * b_new - b_old * b_old) / (4.0 * l.impedance);
        assert!((lhs - rhs).abs() < 1e-9 * lhs.abs().max(1.0), "{} vs {}", lhs, rhs);
    }
}

/// `src/components/luffing_boom.rs`
mod luffing_boom {
    use crane_fmu::components::luffing_boom::*;

    fn seed003() -> LuffingGeometry {
        LuffingGeometry { r1: 1.05, r3: 3.7, r4: 1.4 }
    }

    #[test]
    fn table1_geometry_reproduces_r2_and_stroke() {
        let g = seed003();
        // seed 003, Table 1: r2 = CP = 2.997 m with the boom horizontal
        assert!((g.cylinder(0.0).length - 2.997).abs() < 5e-4);
        // 0 -> 90 deg needs 2.210 m of stroke; h(0) = 1.728 m
        let l90 = g.cylinder(std::f64::consts::FRAC_PI_2).length;
        assert!((l90 - g.cylinder(0.0).length - 2.210).abs() < 1e-3);
        assert!((g.cylinder(0.0).lever_arm - 1.728).abs() < 1e-3);
    }

    #[test]
    fn lever_arm_is_derivative_of_length_and_inverse_kinematics_holds() {
        let g = seed003();
        for k in 0..=18 {
            let th = k as f64 * 5f64.to_radians();
            let e = 1e-6;
            let fd = (g.cylinder(th + e).length - g.cylinder(th - e).length) / (2.0 * e);
            assert!((fd - g.cylinder(th).lever_arm).abs() < 1e-6);
            let back = g.angle_for_length(g.cylinder(th).length);
            assert!((back - th).abs() < 1e-9);
        }
    }
}

/// `src/components/load_holding.rs`
mod load_holding {
    use crane_fmu::components::load_holding::*;
    use crane_fmu::components::ls_valve::LsValveSection;
    use crane_fmu::components::orifice::Orifice;

    fn section() -> LsValveSection {
        LsValveSection {
            nominal_flow_retract: 1e-3,
            nominal_flow_extend: 1e-3,
            meter_out_area_retract: 5e-5,
            meter_out_area_extend: 2.5e-5,
            orifice: Orifice { discharge_coefficient: 0.67, density: 870.0, laminar_pressure: 1e4 },
            max_pressure: 3e7,
            pressure_band: 5e5,
        }
    }

    /// The straightforward solution: 60 bisections of the intermediate pressure on [0, p]
    /// (p_m to 1e-18 p; Q from the better-conditioned side, as in `series_to_tank`).
    fn bisection(s: &LsValveSection, g: f64, area: f64, p: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, p);
        for _ in 0..60 {
            let pm = 0.5 * (lo + hi);
            if g * (p - pm) > s.orifice.flow(area, pm) {
                lo = pm;
            } else {
                hi = pm;
            }
        }
        let pm = 0.5 * (lo + hi);
        if pm > 0.5 * p {
            s.orifice.flow(area, pm)
        } else {
            g * (p - pm)
        }
    }

    #[test]
    fn newton_series_solution_matches_bisection_and_its_slopes_match_differences() {
        let s = section();
        let mut n = 0;
        for &p in &[1.0, 50.0, 3e3, 1e4, 2e5, 1e6, 5e6, 2.4e7, 3.2e7] {
            for &g in &[1e-14, 1e-12, 4e-11, 1e-9, 4e-9, 1e-7] {
                for &area in &[1e-9, 1e-7, 5e-6, 5e-5] {
                    let q = series_to_tank(&s, g, area, p);
                    let b = bisection(&s, g, area, p);
                    assert!((q - b).abs() <= 1e-12 * b.abs() + 1e-22, "p {} g {} area {}: Newton {:e} bisection {:e}", p, g, area, q, b);
                    assert!(q > 0.0 && q <= g * p && q <= s.orifice.flow(area, p) * (1.0 + 1e-12));
                    let (_, qp, qg, qa) = series_to_tank_with_slopes(&s, g, area, p);
                    let c = |f: &dyn Fn(f64) -> f64, x: f64| {
                        let d = 1e-5 * x;
                        (f(x + d) - f(x - d)) / (2.0 * d)
                    };
                    let fp = c(&|x| series_to_tank(&s, g, area, x), p);
                    let fg = c(&|x| series_to_tank(&s, x, area, p), g);
                    let fa = c(&|x| series_to_tank(&s, g, x, p), area);
                    // compared as changes per relative perturbation, with an allowance for the
                    // rounding of q in the difference quotient (1e-9 q)
                    for (a, f, x, w) in [(qp, fp, p, "dp"), (qg, fg, g, "dg"), (qa, fa, area, "darea")] {
                        assert!((a - f).abs() * x <= 1e-6 * (f * x).abs() + 1e-9 * q, "{} at p {} g {} area {}: {:e} vs {:e}", w, p, g, area, a, f);
                    }
                    n += 1;
                }
            }
        }
        assert_eq!(n, 216);
        assert_eq!(series_to_tank(&s, 1e-9, 5e-5, 0.0), 0.0);
        assert_eq!(series_to_tank(&s, 0.0, 5e-5, 1e6), 0.0);
    }
}

/// `src/components/servo_valve.rs`
mod servo_valve {
    use crane_fmu::components::servo_valve::*;

    #[test]
    fn turbulent_law_zero_lap_and_symmetry() {
        let v = ZeroLappedValve { flow_coefficient: 1.919e-4, max_opening: 5e-3, laminar_pressure: 1e4 };
        assert_eq!(v.flows(0.0, 25e6, 0.0, 10e6, 1e6).into_a, 0.0);
        let q = v.flows(2e-3, 25e6, 0.0, 10e6, 1e6);
        assert!((q.into_a / (1.919e-4 * 2e-3 * 15e6f64.sqrt()) - 1.0).abs() < 1e-6);
        assert!((q.out_of_b / (1.919e-4 * 2e-3 * 1e6f64.sqrt()) - 1.0).abs() < 1e-4); // laminar regularisation: (p_lam/dp)²/4
        let r = v.flows(-2e-3, 25e6, 0.0, 10e6, 1e6);
        assert!((r.into_a + 1.919e-4 * 2e-3 * 10e6f64.sqrt()).abs() < 1e-6 * r.into_a.abs());
        assert!((r.out_of_b + 1.919e-4 * 2e-3 * 24e6f64.sqrt()).abs() < 1e-6 * r.out_of_b.abs());
        // saturation at the spool stroke
        assert_eq!(v.flows(9e-3, 25e6, 0.0, 10e6, 1e6).into_a, v.flows(5e-3, 25e6, 0.0, 10e6, 1e6).into_a);
    }
}

/// `src/components/tied_boom.rs`
mod tied_boom {
    use crane_fmu::components::tied_boom::*;
    use crane_fmu::components::timoshenko_beam::BeamSection;

    #[test]
    fn midspan_deflection_is_the_rigid_tilt_plus_the_simply_supported_bending() {
        // Relative to the chord foot-tip the pinned, tip-supported beam bends like a simply
        // supported one: v(L/2) = v_tip/2 + 5 p L^4/(384 E I) + p L^2/(8 G A_s), p = mu g cos(beta).
        let e = 1.08e11;
        let s = BeamSection { youngs_modulus: e, shear_modulus: e / 2.6, second_moment: 0.0838, shear_area: 0.0034, mass_per_length: 550.0 };
        let cb = 10.5 / 96.0;
        for n in [2, 4, 8] {
            let b = TiedBoom::new(s, 96.0, n, cb, [1.5, 2.5], [-10.0, 30.0], 0.0084, e, 0.0443);
            let st = b.static_state(9.81, [0.0, -6e5]).unwrap();
            let p = 550.0 * 9.81 * cb;
            let vt = st.x[b.tip_transverse()];
            let hand = vt / 2.0 + 5.0 * p * 96f64.powi(4) / (384.0 * e * 0.0838) + p * 96f64.powi(2) / (8.0 * s.shear_modulus * 0.0034);
            let mid = st.x[2 * (n / 2) - 1];
            assert!((mid / hand - 1.0).abs() < 1e-9, "n = {}: {} vs {}", n, mid, hand);
            assert!(st.tie_force > 0.0);
        }
    }
}

/// `src/components/flexible_boom.rs`
mod flexible_boom {
    use crane_fmu::components::flexible_boom::*;
    use nalgebra::DVector;

    #[test]
    fn rigid_quantities_and_consistent_vectors() {
        let b = FlexibleBoom::new(30.0, 8000.0, 8.4e8, 6);
        assert!((b.inertia_foot - 8000.0 * 900.0 / 3.0).abs() < 1e-6);
        // The nodal values of w = s² (which satisfies the clamp w(0) = w'(0) = 0 and lies in the
        // Hermite space) give fᵀq = ∫μ s² ds = J0, cᵀq = ∫μ s³ ds and qᵀMq = ∫μ s⁴ ds exactly.
        let mu = 8000.0 / 30.0;
        let mut q = DVector::zeros(b.dofs());
        for i in 0..b.elements {
            let s = (i + 1) as f64 * 5.0;
            q[2 * i] = s * s;
            q[2 * i + 1] = 2.0 * s;
        }
        assert!((b.gravity_vector.dot(&q) - b.inertia_foot).abs() < 1e-9 * b.inertia_foot);
        let c3 = mu * 30f64.powi(4) / 4.0;
        assert!((b.coupling.dot(&q) - c3).abs() < 1e-9 * c3);
        let m4 = mu * 30f64.powi(5) / 5.0;
        assert!(((q.transpose() * &b.mass * &q)[0] - m4).abs() < 1e-9 * m4);
        assert!((b.first_moment - mu * 450.0).abs() < 1e-9);
        let sh = b.shape_at(27.5);
        let (w, dw) = sh.eval(q.as_slice());
        assert!((w - 27.5 * 27.5).abs() < 1e-9 && (dw - 55.0).abs() < 1e-9);
    }

    #[test]
    fn tip_load_deflection_is_exact_and_frequencies_converge_from_above() {
        let mut prev = f64::INFINITY;
        for n in [1, 2, 4, 8] {
            let b = FlexibleBoom::new(30.0, 8000.0, 8.4e8, n);
            let mut load = DVector::zeros(b.dofs());
            load[b.tip_dof()] = -1e4;
            let q = b.stiffness.clone().lu().solve(&load).unwrap();
            let exact = -1e4 * 30f64.powi(3) / (3.0 * 8.4e8);
            assert!((q[b.tip_dof()] - exact).abs() < 1e-9 * exact.abs());
            let f1 = b.clamped_frequencies()[0];
            let fa = b.analytic_cantilever_frequency(0);
            assert!(f1 >= fa * (1.0 - 1e-12) && f1 <= prev, "n = {}: {} vs {}", n, f1, fa);
            prev = f1;
        }
        let b = FlexibleBoom::new(30.0, 8000.0, 8.4e8, 6);
        let f = b.clamped_frequencies();
        assert!((f[0] / b.analytic_cantilever_frequency(0) - 1.0).abs() < 1e-4);
        assert!((f[1] / b.analytic_cantilever_frequency(1) - 1.0).abs() < 2e-3);
    }

    #[test]
    fn free_vibration_period_matches_the_eigenvalue() {
        // M q'' + K q = 0 from a tip-load deflection, integrated with the dynamic Rosenbrock:
        // the tip oscillates at the first eigenfrequency (higher modes are barely excited).
        use crane_fmu::solver::Rosenbrock23Dyn;
        let b = FlexibleBoom::new(30.0, 8000.0, 8.4e8, 4);
        let n = b.dofs();
        let minv_k = b.mass.clone().lu().solve(&b.stiffness).unwrap();
        let mut load = DVector::zeros(n);
        load[b.tip_dof()] = -1e4;
        let q0 = b.stiffness.clone().lu().solve(&load).unwrap();
        let mut y = DVector::zeros(2 * n);
        y.rows_mut(0, n).copy_from(&q0);
        let mut f = |_t: f64, y: &DVector<f64>, dy: &mut DVector<f64>| {
            let acc = -(&minv_k * y.rows(0, n));
            dy.rows_mut(0, n).copy_from(&y.rows(n, n));
            dy.rows_mut(n, n).copy_from(&acc);
        };
        let mut s = Rosenbrock23Dyn::new(1e-8, &vec![0.1; 2 * n], 0.01);
        let (mut t, h) = (0.0, 1e-3);
        let tip = b.tip_dof();
        let mut last = y[tip];
        let mut ups = vec![];
        while t < 5.0 {
            s.integrate(&mut f, t, t + h, &mut y).unwrap();
            t += h;
            if last < 0.0 && y[tip] >= 0.0 {
                ups.push(t - h * y[tip] / (y[tip] - last));
            }
            last = y[tip];
        }
        let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
        let f1 = b.clamped_frequencies()[0];
        assert!((1.0 / period / f1 - 1.0).abs() < 2e-3, "{} Hz vs {} Hz", 1.0 / period, f1);
    }
}

/// `src/solver/bordered_band.rs`
mod bordered_band {
    use crane_fmu::solver::bordered_band::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn bordered_band_solve_matches_dense() {
        // kb = 3 takes the fixed-window kernels on the rows that hold a whole band, other kb
        // and matrices smaller than the band the plain loops: all must agree with dense algebra
        for (n, kb, m) in [(9, 3, 3), (14, 3, 2), (9, 2, 3), (5, 1, 1), (2, 3, 2), (7, 3, 0)] {
            check_against_dense(n, kb, m);
        }
    }

    fn check_against_dense(n: usize, kb: usize, m: usize) {
        let mut a = BorderedBand::zeros(n, kb, m);
        let mut d = DMatrix::zeros(n + m, n + m);
        let mut seed = 1u64 + (n * 31 + kb * 7 + m) as u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for r in 0..n + m {
            for c in 0..n + m {
                let interior = r < n && c < n;
                if interior && r.abs_diff(c) > kb {
                    continue;
                }
                let v = rnd() + if r == c { 4.0 } else { 0.0 };
                a.add(r, c, v);
                d[(r, c)] = v;
            }
        }
        let x = DVector::from_fn(n + m, |i, _| (i as f64 * 0.7).sin());
        let x2 = DVector::from_fn(n, |i, _| (i as f64 * 1.3).cos());
        let b = &d * &x;
        // matrix-vector products and the quadratic form of the band part
        let band_x = |v: &DVector<f64>, i: usize| -> f64 { (0..n).map(|j| d[(i, j)] * v[j]).sum() };
        let (mut y, mut y2, mut yp) = (vec![0.5; n], vec![0.5; n], vec![0.5; n]);
        a.band.mul_add(2.0, &x.as_slice()[..n], &mut y);
        a.band.mul_add2(2.0, &x.as_slice()[..n], -3.0, x2.as_slice(), &mut y2);
        let twice = a.band.clone();
        Band::mul_add_pair(&a.band, 2.0, &x.as_slice()[..n], &twice, -3.0, x2.as_slice(), &mut yp);
        let mut q = 0.0;
        for i in 0..n {
            let e = 0.5 + 2.0 * band_x(&x, i);
            let e2 = e - 3.0 * band_x(&x2, i);
            assert!((y[i] - e).abs() < 1e-12, "n {} kb {} row {}: {} vs {}", n, kb, i, y[i], e);
            assert!((y2[i] - e2).abs() < 1e-12 && (yp[i] - e2).abs() < 1e-12, "n {} kb {} row {}", n, kb, i);
            q += x[i] * band_x(&x, i);
        }
        assert!((a.band.quad(&x.as_slice()[..n]) - q).abs() < 1e-12);
        assert!(a.factor());
        let mut s = b.as_slice().to_vec();
        a.solve(&mut s);
        for i in 0..n + m {
            assert!((s[i] - x[i]).abs() < 1e-12, "n {} kb {} m {}: {} {} {}", n, kb, m, i, s[i], x[i]);
        }
    }
}

/// `src/fmi/instance.rs`
mod instance {
    #[test]
    fn all_finite_finds_every_non_finite_value_at_every_position() {
        for n in 0..11 {
            let base: Vec<f64> = (0..n).map(|i| (i as f64 - 4.0) * 1e300).collect();
            assert!(crane_fmu::fmi::instance::all_finite(&base));
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for i in 0..n {
                    let mut v = base.clone();
                    v[i] = bad;
                    assert!(!crane_fmu::fmi::instance::all_finite(&v), "n = {} position {} value {}", n, i, bad);
                }
            }
        }
    }
}

/// `src/solver/rosenbrock.rs`
mod rosenbrock {
    use nalgebra::{Const, Dyn, OVector, SMatrix, SVector};
    #[test]
    fn inverse_cube_root_matches_pow() {
        for k in -400..=400 {
            let x = 10f64.powf(k as f64 * 0.04) * 1.37;
            let want = x.powf(-1.0 / 3.0);
            assert!((crane_fmu::solver::rosenbrock::control::inv_cbrt(x) / want - 1.0).abs() < 5e-13, "x = {:e}", x);
        }
        assert_eq!(crane_fmu::solver::rosenbrock::control::inv_cbrt(0.0), f64::INFINITY);
        assert!((crane_fmu::solver::rosenbrock::control::inv_cbrt(1e-300) / 1e100 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_state_decaying_to_zero_skips_the_subnormal_range() {
        // y' = −y from 1e-305 (far below the absolute tolerance), stepped like doSteps of 1 s:
        // the decay passes 2.2e-308 within a few steps; the state never is a subnormal number
        // (where every operation on it costs ~100× more) but becomes and stays 0.
        let mut s = Rosenbrock23::<1>::new(Tolerances::from_nominal(1e-6, [1.0]), 1.0);
        let mut y = SVector::<f64, 1>::new(1e-305);
        let mut f = |_: f64, y: &SVector<f64, 1>| -y;
        for k in 0..60 {
            s.integrate(&mut f, k as f64, k as f64 + 1.0, &mut y).unwrap();
            assert!(!y[0].is_subnormal(), "t = {}: {:e}", k + 1, y[0]);
        }
        assert_eq!(y[0], 0.0);
    }

    #[test]
    fn lu_solves_a_pivoting_system_in_both_storages() {
        let a = SMatrix::<f64, 3, 3>::new(0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0);
        let x = SVector::<f64, 3>::new(1.0, -2.0, 0.5);
        let mut b = a * x;
        let (mut f, mut piv) = (a, OVector::<usize, Const<3>>::zeros());
        assert!(lu_factor(&mut f, &mut piv, 3));
        lu_solve(&f, &piv, &mut b, 0, 3);
        assert!((b - x).norm() < 1e-12);
        let mut bd = DVector::from_column_slice((a * x).as_slice());
        let mut fd = DMatrix::from_column_slice(3, 3, a.as_slice());
        let mut pd = OVector::<usize, Dyn>::from_element(3, 0);
        assert!(lu_factor(&mut fd, &mut pd, 3));
        lu_solve(&fd, &pd, &mut bd, 0, 3);
        assert_eq!(bd.as_slice(), b.as_slice(), "same arithmetic in both storages");
    }

    use crane_fmu::solver::rosenbrock::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn stiff_linear_decay_is_stable_and_accurate() {
        // y' = -1e6 (y - cos t): stiff (an explicit method would need h < 2e-6, i.e. 1e6 steps),
        // smooth solution close to cos t.
        let lam = 1e6;
        let mut s = Rosenbrock23::<1>::new(Tolerances::from_nominal(1e-6, [1.0]), 1.0);
        let mut y = SVector::<f64, 1>::new(1.0);
        let mut f = |t: f64, y: &SVector<f64, 1>| SVector::<f64, 1>::new(-lam * (y[0] - t.cos()));
        s.integrate(&mut f, 0.0, 2.0, &mut y).unwrap();
        // exact: y = (lam^2 cos t + lam sin t)/(lam^2+1) + C e^{-lam t}
        let exact = (lam * lam * 2f64.cos() + lam * 2f64.sin()) / (lam * lam + 1.0);
        assert!((y[0] - exact).abs() < 1e-5, "{} vs {}", y[0], exact);
        assert!(s.n_steps < 2000, "too many steps for a stiff problem: {}", s.n_steps);
    }

    #[test]
    fn harmonic_oscillator_converges_with_tolerance() {
        let mut errs = vec![];
        for rel in [1e-4, 1e-6, 1e-8] {
            let mut s = Rosenbrock23::<2>::new(Tolerances::from_nominal(rel, [1.0, 1.0]), 1.0);
            let mut y = SVector::<f64, 2>::new(1.0, 0.0);
            let mut f = |_t: f64, y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -y[0]);
            s.integrate(&mut f, 0.0, 10.0, &mut y).unwrap();
            errs.push((y[0] - 10f64.cos()).abs());
        }
        assert!(errs[1] < errs[0] && errs[2] < errs[1], "{:?}", errs);
        assert!(errs[2] < 2e-5, "{:?}", errs);
    }

    #[test]
    fn split_integration_is_deterministic() {
        // Same result whether integrated in one call or in many (the step size carries over).
        let run = |n: usize| {
            let mut s = Rosenbrock23::<2>::new(Tolerances::from_nominal(1e-6, [1.0, 1.0]), 1.0);
            let mut y = SVector::<f64, 2>::new(1.0, 0.0);
            let mut f = |_t: f64, y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -y[0] - 0.1 * y[1]);
            for k in 0..n {
                s.integrate(&mut f, k as f64 * 5.0 / n as f64, (k + 1) as f64 * 5.0 / n as f64, &mut y).unwrap();
            }
            y
        };
        let a = run(50);
        let b = run(50);
        assert_eq!(a, b);
        assert!((run(1)[0] - a[0]).abs() < 1e-4);
    }

    /// Oscillator y'' = -y with its Jacobian, integrated by the dense method; returns the steps.
    fn oscillator_steps(rel: f64, stop_after: Option<usize>) -> (Vec<DenseStep<2>>, SVector<f64, 2>, Option<DenseStep<2>>) {
        let mut s = Rosenbrock23::<2>::new(Tolerances::from_nominal(rel, [1.0, 1.0]), 1.0);
        let mut y = SVector::<f64, 2>::new(1.0, 0.0);
        let mut f = |_t: f64, y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -y[0]);
        let mut jac = |_f: &mut _, _t: f64, _y: &SVector<f64, 2>, _f0: &SVector<f64, 2>, _h: f64| (SMatrix::<f64, 2, 2>::new(0.0, 1.0, -1.0, 0.0), SVector::<f64, 2>::zeros());
        let mut steps = vec![];
        let mut on_step = |st: &DenseStep<2>| {
            steps.push(*st);
            stop_after.map_or(false, |n| steps.len() >= n)
        };
        let hit = s.integrate_dense_with_jacobian(&mut f, &mut jac, 0.0, 10.0, &mut y, &mut on_step).unwrap();
        (steps, y, hit)
    }

    #[test]
    fn dense_output_is_continuous_and_follows_the_solution_between_steps() {
        let (steps, y, hit) = oscillator_steps(1e-4, None);
        assert!(hit.is_none());
        assert!(steps.len() > 10, "{}", steps.len());
        assert_eq!(steps.last().unwrap().t1, 10.0);
        assert_eq!(steps.last().unwrap().y1, y);
        let (mut worst_dense, mut worst_linear, mut worst_end) = (0.0_f64, 0.0_f64, 0.0_f64);
        for (n, st) in steps.iter().enumerate() {
            // the interpolant passes through both step ends, and steps join up
            assert_eq!(st.eval(st.t0), st.y0);
            assert_eq!(st.eval(st.t1), st.y1);
            if n > 0 {
                assert_eq!(steps[n - 1].t1, st.t0);
                assert_eq!(steps[n - 1].y1, st.y0);
            }
            // Against the exact solution from the step's start (local error) at its end and at
            // interior points: the interpolant's error stays at the level of the step's own
            // error, while straight lines between the ends would be far worse.
            let exact = |t: f64| {
                let (c, s) = ((t - st.t0).cos(), (t - st.t0).sin());
                SVector::<f64, 2>::new(st.y0[0] * c + st.y0[1] * s, -st.y0[0] * s + st.y0[1] * c)
            };
            worst_end = worst_end.max((st.y1 - exact(st.t1)).amax());
            for q in [0.25, 0.5, 0.75] {
                let t = st.t0 + q * (st.t1 - st.t0);
                worst_dense = worst_dense.max((st.eval(t) - exact(t)).amax());
                let lin = st.y0 + (st.y1 - st.y0) * q;
                worst_linear = worst_linear.max((lin - exact(t)).amax());
            }
        }
        assert!(worst_dense < 2.0 * worst_end, "dense {worst_dense:e}, step ends {worst_end:e}");
        assert!(worst_dense < 0.2 * worst_linear, "dense {worst_dense:e}, linear {worst_linear:e}");
    }

    #[test]
    fn dense_integration_stops_after_the_step_the_caller_flags() {
        let (steps, y, hit) = oscillator_steps(1e-6, Some(3));
        assert_eq!(steps.len(), 3);
        let st = hit.expect("stopped");
        assert_eq!(st.t1, steps[2].t1);
        assert!(st.t1 < 10.0);
        assert_eq!(y, st.y1);
    }

    #[test]
    fn fixed_and_dynamic_storage_take_the_same_steps_bit_for_bit() {
        let mut s = Rosenbrock23::<2>::new(Tolerances::from_nominal(1e-6, [1.0, 1.0]), 1.0);
        let mut y = SVector::<f64, 2>::new(1.0, 0.0);
        let mut f = |_t: f64, y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -1e3 * y[0] - 0.3 * y[1]);
        s.integrate(&mut f, 0.0, 1.0, &mut y).unwrap();
        let mut d = Rosenbrock23Dyn::new(1e-6, &[1.0, 1.0], 1.0);
        let mut yd = DVector::from_vec(vec![1.0, 0.0]);
        let mut g = |_t: f64, y: &DVector<f64>, out: &mut DVector<f64>| {
            out[0] = y[1];
            out[1] = -1e3 * y[0] - 0.3 * y[1];
        };
        d.integrate(&mut g, 0.0, 1.0, &mut yd).unwrap();
        // one implementation: the storage changes nothing, down to the last bit
        assert_eq!((d.n_steps, d.n_rejected, d.n_rhs), (s.n_steps, s.n_rejected, s.n_rhs));
        assert_eq!(yd.as_slice(), y.as_slice());
    }

    #[test]
    fn second_order_schur_solve_matches_the_dense_solve() {
        // damped oscillator chain written as y = [p, v]
        let f = |_t: f64, y: &DVector<f64>, o: &mut DVector<f64>| {
            let (p, v) = (&y.as_slice()[..3], &y.as_slice()[3..]);
            o[0] = v[0];
            o[1] = v[1];
            o[2] = v[2];
            o[3] = -2e4 * p[0] + 1e4 * p[1] - 0.5 * v[0] + (p[0] * p[0]).sin();
            o[4] = 1e4 * p[0] - 2e4 * p[1] + 1e4 * p[2] - 0.1 * v[1];
            o[5] = 1e4 * p[1] - 1e4 * p[2] - 3.0 * v[2];
        };
        let y0 = DVector::from_vec(vec![0.1, -0.05, 0.02, 0.0, 1.0, 0.0]);
        let mut a = Rosenbrock23Dyn::new(1e-6, &[1.0; 6], 1.0);
        let mut b = Rosenbrock23Dyn::new(1e-6, &[1.0; 6], 1.0).with_second_order(3);
        let (mut ya, mut yb) = (y0.clone(), y0.clone());
        a.integrate(&mut f.clone(), 0.0, 0.5, &mut ya).unwrap();
        b.integrate(&mut f.clone(), 0.0, 0.5, &mut yb).unwrap();
        assert!((&ya - &yb).amax() < 1e-9, "{} vs {}", ya, yb);
        assert!(b.n_rhs == a.n_rhs);
    }

    #[test]
    fn stiff_decay_and_split_determinism() {
        let run = |n: usize| {
            let mut s = Rosenbrock23Dyn::new(1e-6, &[1.0], 1.0);
            let mut y = DVector::from_vec(vec![1.0]);
            let mut f = |t: f64, y: &DVector<f64>, o: &mut DVector<f64>| o[0] = -1000.0 * (y[0] - t.cos());
            for k in 0..n {
                s.integrate(&mut f, k as f64 * 2.0 / n as f64, (k + 1) as f64 * 2.0 / n as f64, &mut y).unwrap();
            }
            (y[0], s.n_steps)
        };
        let exact = (1e6 * 2f64.cos() + 1e3 * 2f64.sin()) / (1e6 + 1.0);
        let (a, steps) = run(1);
        let mut s = Rosenbrock23::<1>::new(Tolerances::from_nominal(1e-6, [1.0]), 1.0);
        let mut y = SVector::<f64, 1>::new(1.0);
        let mut f = |t: f64, y: &SVector<f64, 1>| SVector::<f64, 1>::new(-1000.0 * (y[0] - t.cos()));
        s.integrate(&mut f, 0.0, 2.0, &mut y).unwrap();
        assert!((a - exact).abs() < 1e-5 && steps < 1000, "{} vs {} in {} steps", a, exact, steps);
        assert_eq!(steps, s.n_steps, "same method, same steps as the fixed-size integrator");
        assert_eq!(a, y[0]);
        assert_eq!(run(20), run(20));
    }
}

/// `src/solver/structured.rs`
mod structured {
    use crane_fmu::solver::structured::*;
    use crane_fmu::solver::Rosenbrock23Dyn;
    use nalgebra::{DMatrix, DVector};

    /// Dense exact Jacobian of a linear system, as a structured solver: same steps as the
    /// difference-Jacobian path.
    struct Dense {
        a: DMatrix<f64>,
        lu: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    }
    impl StructuredJacobian for Dense {
        fn factor(&mut self, _t: f64, _y: &DVector<f64>, _f0: &DVector<f64>, hd: f64) -> bool {
            let n = self.a.nrows();
            self.lu = Some((DMatrix::identity(n, n) - &self.a * hd).lu());
            true
        }
        fn solve(&mut self, x: &mut DVector<f64>) {
            let s = self.lu.as_ref().unwrap().solve(x).unwrap();
            x.copy_from(&s);
        }
        fn autonomous(&self) -> bool {
            true
        }
    }

    #[test]
    fn structured_path_matches_the_difference_jacobian_path() {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -1e4, -0.5, 2e3, 0.0, 0.0, -50.0]);
        let y0 = DVector::from_vec(vec![0.1, 0.0, 1.0]);
        let mut f = |_t: f64, y: &DVector<f64>, o: &mut DVector<f64>| o.copy_from(&(&a * y));
        let mut s1 = Rosenbrock23Dyn::new(1e-6, &[1.0; 3], 1.0);
        let mut s2 = Rosenbrock23Dyn::new(1e-6, &[1.0; 3], 1.0);
        let (mut y1, mut y2) = (y0.clone(), y0.clone());
        s1.integrate(&mut f, 0.0, 1.0, &mut y1).unwrap();
        let mut j = Dense { a: a.clone(), lu: None };
        s2.integrate_structured(&mut f, &mut j, 0.0, 1.0, &mut y2).unwrap();
        assert!((&y1 - &y2).amax() < 1e-8, "{} vs {}", y1, y2);
        assert!(s1.n_steps.abs_diff(s2.n_steps) <= 2, "{} vs {} steps", s1.n_steps, s2.n_steps);
        assert!(s2.n_rhs < s1.n_rhs / 2, "no difference Jacobian: {} vs {}", s2.n_rhs, s1.n_rhs);
    }
}

/// `src/components/elastic_rope.rs`
mod elastic_rope {
    use crane_fmu::components::elastic_rope::*;

    /// Hand values: E·A/l0 = 1e11·2e-4/10 = 2e6 N/m; 5 mm stretch carries 10 kN, a shortening
    /// rate adds −d·v; slack gives 0; the energy ½k·d² = 25 J; rounding only inside ±width.
    #[test]
    fn the_rope_law_by_hand() {
        let r = ElasticRope::new(10.0, 2e-4, 1e11, 2e3);
        assert!((r.stiffness - 2e6).abs() < 1e-6);
        assert!((r.tension(10.005, 0.0) - 1e4).abs() < 1e-6); // 10.005 is stored to ~2e-15 m
        assert!((r.tension(10.005, -0.5) - 9e3).abs() < 1e-6);
        assert_eq!(r.tension(9.9, 0.0), 0.0);
        assert!((r.energy(10.005) - 25.0).abs() < 1e-9);
        assert_eq!(r.energy(9.0), 0.0);
        assert!((r.static_length(1e4) - 10.005).abs() < 1e-12);
        let s = r.with_slack_width(1.0);
        assert_eq!(s.tension(10.005, 0.0), r.tension(10.005, 0.0));
        assert_eq!(s.tension(10.0, 0.0), 0.25); // (0 + 1)²/(4·1) at the kink
        assert_eq!(s.tension(9.9, 0.0), 0.0);
    }
}

/// `src/dual.rs`
mod dual {
    use crane_fmu::portable_math::PortableMath;
    use nalgebra::{Const, U1};
    use crane_fmu::dual::*;

    /// The chain rules against central differences of the same `libm` functions.
    #[test]
    fn elementary_derivatives_match_central_differences() {
        let fd = |f: &dyn Fn(f64) -> f64, x: f64| {
            let h = 1e-6 * x.abs().max(1.0);
            (f(x + h) - f(x - h)) / (2.0 * h)
        };
        for &x in &[0.3, 0.7, 1.3, 2.1] {
            let d = var::<1>(x, 0);
            let cases: [(Dual<1>, &dyn Fn(f64) -> f64); 10] = [
                (d.libm_sin(), &|x: f64| x.libm_sin()),
                (d.libm_cos(), &|x: f64| x.libm_cos()),
                (d.libm_tanh(), &|x: f64| x.libm_tanh()),
                (d.libm_exp(), &|x: f64| x.libm_exp()),
                (d.libm_ln(), &|x: f64| x.libm_ln()),
                (d.libm_powf(Dual::c(1.7)), &|x: f64| x.libm_powf(1.7)),
                (d.libm_atan2(Dual::c(0.4)), &|x: f64| x.libm_atan2(0.4)),
                (Dual::c(0.4).libm_atan2(d), &|x: f64| 0.4f64.libm_atan2(x)),
                (Real::sqrt(d), &|x: f64| x.sqrt()),
                (d.libm_hypot(Dual::c(0.9)), &|x: f64| x.libm_hypot(0.9)),
            ];
            for (k, (v, f)) in cases.iter().enumerate() {
                assert_eq!(v.re, f(x), "value of case {}", k);
                let dv = v.eps.unwrap_generic(Const::<1>, U1)[0];
                assert!((dv - fd(*f, x)).abs() < 1e-8 * dv.abs().max(1.0), "case {} at {}: {} vs {}", k, x, dv, fd(*f, x));
            }
        }
    }

    /// x·y/(x + y) by hand: ∂/∂x = y²/(x + y)², ∂/∂y = x²/(x + y)².
    #[test]
    fn arithmetic_gives_the_hand_derivatives() {
        let (x, y) = (var::<2>(2.0, 0), var::<2>(3.0, 1));
        let f = x * y / (x + y);
        let d = f.eps.unwrap_generic(Const::<2>, U1);
        // (num-dual divides by multiplying with the reciprocal: the value may differ from the
        // f64 quotient in the last bit; only the derivatives of the dual pass are used)
        assert!((f.re - 1.2).abs() < 1e-15);
        assert!((d[0] - 9.0 / 25.0).abs() < 1e-15 && (d[1] - 4.0 / 25.0).abs() < 1e-15);
    }
}
