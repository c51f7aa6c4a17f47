//! `hilight tradeoff`'s measures against values worked by hand: the worst
//! relative error (a fraction of max(1, reference value)), split into rim
//! and interior, and the flicker of a sequence.

use glam::Vec3;
use hilight::tradeoff::{flicker, relative_error};

#[test]
fn relative_error_by_hand() {
    // Pixel 0, interior: 0.5 against 0.2 is 0.3 of max(1, 0.2) = 1.
    // Pixel 1, interior: 3.0 against 4.0 is 1/4 of max(1, 4) = 4.
    // Pixel 2, the reference covers half: blue 0.1 against 0, 0.1.
    // Pixel 3, the test covers it, the reference does not: 0.05.
    let reference = [
        Vec3::new(0.2, 0.0, 0.0),
        Vec3::new(0.0, 4.0, 0.0),
        Vec3::ZERO,
        Vec3::ZERO,
    ];
    let test = [
        Vec3::new(0.5, 0.0, 0.0),
        Vec3::new(0.0, 3.0, 0.0),
        Vec3::new(0.0, 0.0, 0.1),
        Vec3::new(0.05, 0.0, 0.0),
    ];
    let error = relative_error(
        (&reference, &[1.0, 1.0, 0.5, 0.0]),
        (&test, &[1.0, 1.0, 0.5, 1.0]),
    );
    assert!((error.interior - 0.3).abs() < 1e-7, "{error:?}");
    assert!((error.rim - 0.1).abs() < 1e-7, "{error:?}");
    assert!((error.worst() - 0.3).abs() < 1e-7);
    // Without pixel 0 the interior's worst is pixel 1's quarter.
    let error = relative_error(
        (&reference[1..], &[1.0, 0.5, 0.0]),
        (&test[1..], &[1.0, 0.5, 1.0]),
    );
    assert!((error.interior - 0.25).abs() < 1e-7, "{error:?}");
    // Above 1 it is relative: 6 against 4 is 0.5, not 2; below 1 absolute.
    let error = relative_error(
        (&[Vec3::splat(4.0), Vec3::splat(0.5)], &[1.0, 1.0]),
        (&[Vec3::new(4.0, 6.0, 4.0), Vec3::splat(0.6)], &[1.0, 1.0]),
    );
    assert_eq!(error.interior, 0.5);
    assert_eq!(error.rim, 0.0);
}

#[test]
fn a_constant_image_has_no_flicker() {
    let frame = vec![12u8, 200, 7, 0, 255, 90];
    let sequence = vec![frame; 6];
    let measured = flicker(&sequence, &sequence).unwrap();
    assert_eq!((measured.mean, measured.max), (0.0, 0));
    // Against a constant reference too, a constant image (even a wrong one)
    // does not flicker.
    let wrong = vec![vec![40u8; 6]; 6];
    let measured = flicker(&sequence, &wrong).unwrap();
    assert_eq!((measured.mean, measured.max), (0.0, 0));
}

#[test]
fn a_sequence_alternating_by_delta_flickers_by_delta() {
    let delta = 9u8;
    let reference = vec![vec![100u8; 12]; 7];
    let alternating: Vec<Vec<u8>> = (0..7)
        .map(|t| vec![100 + delta * (t % 2) as u8; 12])
        .collect();
    let measured = flicker(&reference, &alternating).unwrap();
    assert_eq!(measured.mean, f64::from(delta));
    assert_eq!(measured.max, u16::from(delta));
    // The reference alternating the same way: the change is right, no flicker.
    let measured = flicker(&alternating, &alternating).unwrap();
    assert_eq!((measured.mean, measured.max), (0.0, 0));
    // Half the channels alternating: the mean halves, the worst stays.
    let half: Vec<Vec<u8>> = alternating
        .iter()
        .map(|frame| [&frame[..6], &reference[0][..6]].concat())
        .collect();
    let measured = flicker(&reference, &half).unwrap();
    assert_eq!(measured.mean, f64::from(delta) / 2.0);
    assert_eq!(measured.max, u16::from(delta));
}
