//! Figures: the [`Figure`] trait, SVG and PNG rendering, [`save_figure`], and the font every
//! mantra figure uses, shipped with the crate so that no system font is needed: DejaVu Sans (`assets/fonts/DejaVuSans.ttf`, Bitstream Vera license with
//! public-domain DejaVu changes, `assets/fonts/LICENSE-DejaVu.txt`), rendered through
//! plotters' `ab_glyph` backend.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::io::write_atomic;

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

/// An error drawing or saving a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The bundled font could not be loaded.
    #[error(transparent)]
    Font(#[from] FontError),
    /// Plotters failed to draw.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// The data cannot be drawn (no rows, missing columns, ...).
    #[error("{0}")]
    Data(String),
    /// The data could not be read (the error of the module that holds it).
    #[error(transparent)]
    Input(Box<dyn std::error::Error + Send + Sync>),
    /// The figure file could not be written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The figure file has an extension mantra cannot write.
    #[error("{}: unsupported figure format (use .svg or .png)", .0.display())]
    Format(PathBuf),
}

impl PlotError {
    /// Wraps a plotters error.
    pub fn draw<E: std::fmt::Display>(error: E) -> PlotError {
        PlotError::Draw(error.to_string())
    }
}

/// A figure that can be drawn on any plotters backend.
pub trait Figure {
    /// Size in pixels (width, height).
    fn size(&self) -> (u32, u32);
    /// Draws the figure on `root` (already registered font, white background not yet
    /// filled).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// Renders a figure as SVG text.
pub fn render_svg(figure: &impl Figure) -> Result<String, PlotError> {
    register_bundled_font()?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, figure.size()).into_drawing_area();
        root.fill(&WHITE).map_err(PlotError::draw)?;
        figure.draw(&root)?;
        root.present().map_err(PlotError::draw)?;
    }
    Ok(svg)
}

/// Renders a figure as a PNG file's bytes (8-bit RGB).
pub fn render_png(figure: &impl Figure) -> Result<Vec<u8>, PlotError> {
    register_bundled_font()?;
    let (w, h) = figure.size();
    let mut pixels = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        figure.draw(&root)?;
        root.present().map_err(PlotError::draw)?;
    }
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(PlotError::draw)?;
        writer.write_image_data(&pixels).map_err(PlotError::draw)?;
    }
    Ok(bytes)
}

/// Saves a figure to `path` (atomically), as SVG or PNG after its extension.
pub fn save_figure(figure: &impl Figure, path: &Path) -> Result<(), PlotError> {
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let bytes = match extension.as_deref() {
        Some("svg") => render_svg(figure)?.into_bytes(),
        Some("png") => render_png(figure)?,
        _ => return Err(PlotError::Format(path.to_path_buf())),
    };
    write_atomic(path, &bytes).map_err(|source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Square;

    impl Figure for Square {
        fn size(&self) -> (u32, u32) {
            (40, 30)
        }
        fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
            root.draw(&Rectangle::new([(10, 10), (20, 20)], BLACK.filled()))
                .map_err(PlotError::draw)
        }
    }

    #[test]
    fn figures_save_as_svg_or_png_and_other_extensions_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let svg = dir.path().join("f.svg");
        save_figure(&Square, &svg).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.starts_with("<svg") && text.contains("<rect"), "{text}");
        let png_path = dir.path().join("f.png");
        save_figure(&Square, &png_path).unwrap();
        let bytes = std::fs::read(&png_path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (40, 30));
        // Pixel (15, 15) is inside the black square, (2, 2) is white background.
        let px = |x: usize, y: usize| buf[(y * 40 + x) * 3];
        assert_eq!((px(15, 15), px(2, 2)), (0, 255));
        let e = save_figure(&Square, &dir.path().join("f.jpg")).unwrap_err();
        assert!(
            e.to_string()
                .ends_with("f.jpg: unsupported figure format (use .svg or .png)")
        );
    }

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
