//! Finite-difference checks of the hand-written backward pass.
#![allow(clippy::needless_range_loop, reason = "k indexes the parameters and their gradient")]

use super::*;

fn small(weight_norm: bool) -> Architecture {
    Architecture { latent_dim: 3, hidden: 12, layers: 4, skip: Some(2), weight_norm, dropout: 0.0 }
}

/// `L = Σ_j c_j f_j` for fixed `c`: smooth in the parameters away from ReLU kinks.
fn functional(dec: &Decoder, input: &[f32], c: &[f32]) -> f64 {
    let arch = dec.architecture();
    let n = c.len();
    let mut ws = Workspace::default();
    ws.prepare(arch, dec.layout(), n);
    ws.input.copy_from_slice(input);
    forward(arch, dec.layout(), dec.params(), &dec.effective_weights(), &mut ws, None);
    ws.output().iter().zip(c).map(|(f, c)| f64::from(f * c)).sum()
}

fn check(weight_norm: bool) {
    let arch = small(weight_norm);
    let dec = Decoder::new(&arch, 7).expect("valid");
    let n = 9;
    let mut rng = Pcg64::seed_from_u64(3);
    let input: Vec<f32> = (0..n * arch.input_dim()).map(|_| rng.random_range(-1.0..1.0)).collect();
    let c: Vec<f32> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
    let weights = dec.effective_weights();
    let mut ws = Workspace::default();
    ws.prepare(&arch, dec.layout(), n);
    ws.input.copy_from_slice(&input);
    forward(&arch, dec.layout(), dec.params(), &weights, &mut ws, None);
    let mut grad = vec![0.0f32; dec.params().len()];
    backward(&arch, dec.layout(), &weights, &mut ws, &c, 0.0, Some(&mut grad));
    dec.weight_norm_backward(&weights, &mut grad);
    // Central differences at h; where one straddles a ReLU kink (a pre-activation within h of
    // zero) it is off, so a mismatch is re-measured at h/5 before it counts.
    let fd = |f: &dyn Fn(f32) -> f64, h: f32| (f(h) - f(-h)) / f64::from(2.0 * h);
    let close = |fd: f64, g: f32| (fd - f64::from(g)).abs() <= 2e-2 * fd.abs() + 2e-4;
    let mut checked = 0;
    for k in 0..dec.params().len() {
        let f = |h: f32| {
            let mut d = dec.clone();
            d.params_mut()[k] += h;
            functional(&d, &input, &c)
        };
        let ok = close(fd(&f, 1e-3), grad[k]) || close(fd(&f, 2e-4), grad[k]);
        assert!(ok, "parameter {k}: backward {} vs finite difference {}", grad[k], fd(&f, 1e-3));
        checked += usize::from(grad[k] != 0.0);
    }
    assert!(checked > dec.params().len() / 2, "most parameters get a gradient");
    for k in 0..input.len() {
        let f = |h: f32| {
            let mut p = input.clone();
            p[k] += h;
            functional(&dec, &p, &c)
        };
        let g = ws.grad_input[k];
        assert!(close(fd(&f, 1e-3), g) || close(fd(&f, 2e-4), g), "input {k}: backward {g}");
    }
}

#[test]
fn gradients_match_finite_differences() {
    check(false);
}

#[test]
fn weight_norm_gradients_match_finite_differences() {
    check(true);
}

#[test]
fn default_is_the_original_network() {
    let arch = Architecture::default();
    let layout = arch.layout();
    assert_eq!(layout.len(), 9);
    // The layer before the skip leaves room for [z, x]; the skip layer takes 124 again.
    assert_eq!(layout[3].outputs, 124 - 19);
    assert_eq!(layout[4].inputs, 124);
    assert_eq!(layout[8].outputs, 1);
    assert_eq!(
        arch.n_params(),
        19 * 124 + 124 + 2 * (124 * 124 + 124) + 124 * 105 + 105 + 4 * (124 * 124 + 124) + 124 + 1
    );
}

#[test]
fn bad_sizes_are_refused() {
    let mut a = Architecture { skip: Some(8), ..Architecture::default() };
    assert!(a.validate().is_err());
    a.skip = Some(4);
    a.hidden = 10;
    assert!(a.validate().is_err());
    a.hidden = 124;
    a.dropout = 1.0;
    assert!(a.validate().is_err());
}
