//! The font every mantra figure uses, shipped with the crate so that no system font is
//! needed: DejaVu Sans (`assets/fonts/DejaVuSans.ttf`, Bitstream Vera license with
//! public-domain DejaVu changes, `assets/fonts/LICENSE-DejaVu.txt`), rendered through
//! plotters' `ab_glyph` backend.

use std::sync::OnceLock;

use plotters::style::FontStyle;

/// The bundled DejaVu Sans font file.
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The font family name under which the bundled font is registered; plotters' default
/// family (`FontFamily::SansSerif`, the name `sans-serif`) resolves to it, so plain
/// `("sans-serif", 14)` text styles work.
pub const FONT_FAMILY: &str = "sans-serif";

/// The bundled font could not be registered (a corrupt font file).
#[derive(Debug, Clone, thiserror::Error)]
#[error("the bundled font (assets/fonts/DejaVuSans.ttf) could not be loaded")]
pub struct FontError;

/// Registers the bundled font with plotters, for every style (normal, bold, oblique,
/// italic all use the one regular face). Call before drawing any text; calling it again is
/// free.
pub fn register_bundled_font() -> Result<(), FontError> {
    static REGISTERED: OnceLock<Result<(), FontError>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            for style in [
                FontStyle::Normal,
                FontStyle::Bold,
                FontStyle::Oblique,
                FontStyle::Italic,
            ] {
                plotters::style::register_font(FONT_FAMILY, style, DEJAVU_SANS)
                    .map_err(|_| FontError)?;
            }
            Ok(())
        })
        .clone()
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::*;

    #[test]
    fn text_renders_with_the_bundled_font_into_a_bitmap() {
        register_bundled_font().unwrap();
        register_bundled_font().unwrap();
        let (w, h) = (120u32, 40u32);
        let mut pixels = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
            root.draw(&Text::new(
                "manip_dist",
                (4, 8),
                (FONT_FAMILY, 18).into_font().color(&BLACK),
            ))
            .unwrap();
            root.present().unwrap();
        }
        let dark = pixels.iter().filter(|&&p| p < 128).count();
        assert!(dark > 100, "only {dark} dark subpixels: no glyphs drawn");
        // Text measured by the bundled font: a longer string is wider.
        let font = (FONT_FAMILY, 18).into_font();
        let short = font.box_size("ab").unwrap().0;
        let long = font.box_size("abcdefgh").unwrap().0;
        assert!(long > 3 * short / 2, "{short} vs {long}");
    }
}
