//! Error measures between two tone-mapped 8-bit RGB images of equal size
//! (the PNG-equivalent images: what a viewer sees).

/// The error of one image against a reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageError {
    /// Peak signal-to-noise ratio in dB, peak 255, over every channel of
    /// every pixel; +∞ for identical images.
    pub psnr_db: f64,
    /// The largest absolute difference of any channel, in 8-bit levels (0–255).
    pub max_abs: u8,
    /// The mean of NVIDIA's ꟻLIP error map (0 = identical, 1 = as different
    /// as can be), at ꟻLIP's default 67 pixels per degree.
    pub flip: f64,
}

/// Every measure of `test` against `reference`, both `width`×`height` RGB8.
///
/// # Panics
/// If the buffers are not both `width·height·3` bytes long (the caller
/// renders both at the scene's resolution).
pub fn measure(reference: &[u8], test: &[u8], width: u32, height: u32) -> ImageError {
    let pixels = width as usize * height as usize * 3;
    assert!(
        reference.len() == pixels && test.len() == pixels,
        "image sizes differ"
    );
    ImageError {
        psnr_db: psnr(reference, test),
        max_abs: max_abs(reference, test),
        flip: flip(reference, test, width, height),
    }
}

/// PSNR = 10·log10(255² / MSE) in dB over all channels; +∞ when the images
/// are identical (MSE = 0), and for empty images, which cannot differ.
pub fn psnr(reference: &[u8], test: &[u8]) -> f64 {
    let squared: u64 = reference
        .iter()
        .zip(test)
        .map(|(&a, &b)| u64::from(a.abs_diff(b)).pow(2))
        .sum();
    if squared == 0 {
        return f64::INFINITY;
    }
    let mse = squared as f64 / reference.len() as f64;
    10.0 * (255.0f64.powi(2) / mse).log10()
}

/// The largest absolute channel difference in 8-bit levels.
pub fn max_abs(reference: &[u8], test: &[u8]) -> u8 {
    reference
        .iter()
        .zip(test)
        .map(|(&a, &b)| a.abs_diff(b))
        .max()
        .unwrap_or(0)
}

/// The mean ꟻLIP error (LDR ꟻLIP, sRGB inputs) of `test` against `reference`.
pub fn flip(reference: &[u8], test: &[u8], width: u32, height: u32) -> f64 {
    let reference = nv_flip::FlipImageRgb8::with_data(width, height, reference);
    let test = nv_flip::FlipImageRgb8::with_data(width, height, test);
    let map = nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    f64::from(nv_flip::FlipPool::from_image(&map).mean())
}

/// A PSNR for tables: one decimal, "inf" for identical images.
pub fn format_psnr(psnr_db: f64) -> String {
    if psnr_db.is_infinite() {
        "inf".to_string()
    } else {
        format!("{psnr_db:.1}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_images_have_infinite_psnr_and_no_error() {
        let image = [0u8, 17, 255, 128, 64, 3];
        assert_eq!(psnr(&image, &image), f64::INFINITY);
        assert_eq!(format_psnr(psnr(&image, &image)), "inf");
        assert_eq!(max_abs(&image, &image), 0);
        assert_eq!(psnr(&[], &[]), f64::INFINITY);
    }

    #[test]
    fn psnr_by_hand() {
        // One channel of four off by 255: MSE = 255²/4, PSNR = 10·log10(4) = 6.0206 dB.
        let psnr_db = psnr(&[0, 0, 0, 0], &[255, 0, 0, 0]);
        assert!((psnr_db - 6.020_599_9).abs() < 1e-6, "{psnr_db}");
        // Every channel off by 1: MSE = 1, PSNR = 20·log10(255) = 48.1308 dB.
        let psnr_db = psnr(&[10, 20, 30], &[11, 19, 31]);
        assert!((psnr_db - 48.130_803_6).abs() < 1e-6, "{psnr_db}");
        assert_eq!(format_psnr(psnr_db), "48.1");
        // Black against white everywhere: 0 dB.
        assert_eq!(psnr(&[0; 6], &[255; 6]), 0.0);
    }

    #[test]
    fn max_abs_by_hand() {
        assert_eq!(max_abs(&[0, 200, 7], &[3, 100, 7]), 100);
        assert_eq!(max_abs(&[255, 0], &[0, 255]), 255);
    }

    #[test]
    fn flip_is_zero_for_identical_images_and_grows_with_the_difference() {
        let (width, height) = (16, 16);
        let grey = vec![128u8; 16 * 16 * 3];
        assert_eq!(flip(&grey, &grey, width, height), 0.0);
        let near = vec![132u8; 16 * 16 * 3];
        let far = vec![250u8; 16 * 16 * 3];
        let small = flip(&grey, &near, width, height);
        let large = flip(&grey, &far, width, height);
        assert!(
            0.0 < small && small < large && large <= 1.0,
            "{small} {large}"
        );
    }

    #[test]
    fn measure_collects_all_three() {
        let a = vec![0u8; 4 * 4 * 3];
        let mut b = a.clone();
        b[0] = 51;
        let error = measure(&a, &b, 4, 4);
        assert_eq!(error.max_abs, 51);
        // MSE = 51²/48, PSNR = 10·log10(255²·48/51²) = 10·log10(25·48) = 30.792 dB.
        assert!(
            (error.psnr_db - 30.791_812).abs() < 1e-5,
            "{}",
            error.psnr_db
        );
        assert!(error.flip > 0.0);
    }
}
