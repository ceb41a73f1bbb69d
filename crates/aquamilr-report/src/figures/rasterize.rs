//! SVG → PNG with resvg, text set in a sans-serif font found among the system's fonts.
//!
//! The fonts are looked up once (`fontdb`'s system font folders, e.g. DejaVu Sans under
//! `/usr/share/fonts/truetype/dejavu`). On a machine without any font the PNGs are still
//! written, only without their text (titles, labels, legends); the SVGs keep their text.

use std::path::Path;

use resvg::tiny_skia;
use resvg::usvg;

use super::canvas::draw_failure;
use crate::error::ReportError;

/// Pixels of PNG per SVG pixel.
const SCALE: f32 = 2.0;

/// Families tried for `sans-serif`, best first; failing all, the first family with "Sans" in
/// its name, then any family.
const SANS_FAMILIES: [&str; 6] =
    ["DejaVu Sans", "Liberation Sans", "Noto Sans", "Arial", "Helvetica", "FreeSans"];

/// Turns SVG text into PNG bytes; holds the font database so fonts are loaded once.
pub struct Rasterizer {
    options: usvg::Options<'static>,
    /// The family that stands for `sans-serif`, `None` when the system has no font.
    pub sans_family: Option<String>,
}

impl Rasterizer {
    /// Loads the system's fonts and picks the sans-serif family.
    pub fn new() -> Self {
        let mut options = usvg::Options::default();
        let database = options.fontdb_mut();
        database.load_system_fonts();
        let families: Vec<String> =
            database.faces().filter_map(|face| face.families.first().map(|(name, _)| name.clone())).collect();
        let sans_family = SANS_FAMILIES
            .iter()
            .find(|wanted| families.iter().any(|f| f == *wanted))
            .map(|f| f.to_string())
            .or_else(|| families.iter().find(|f| f.contains("Sans")).cloned())
            .or_else(|| families.iter().min().cloned());
        if let Some(family) = &sans_family {
            database.set_sans_serif_family(family.clone());
            options.font_family = family.clone();
        }
        Self { options, sans_family }
    }

    /// The PNG of `svg` at twice its size, on white.
    pub fn png(&self, svg: &str, path_for_errors: &Path) -> Result<Vec<u8>, ReportError> {
        let tree = usvg::Tree::from_str(svg, &self.options).map_err(|e| draw_failure(path_for_errors, e))?;
        let size = tree
            .size()
            .to_int_size()
            .scale_by(SCALE)
            .ok_or_else(|| draw_failure(path_for_errors, "the figure has no area"))?;
        let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
            .ok_or_else(|| draw_failure(path_for_errors, "the figure is too large to rasterise"))?;
        pixmap.fill(tiny_skia::Color::WHITE);
        resvg::render(&tree, tiny_skia::Transform::from_scale(SCALE, SCALE), &mut pixmap.as_mut());
        pixmap.encode_png().map_err(|e| draw_failure(path_for_errors, e))
    }
}

impl Default for Rasterizer {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SVG: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="20">
        <rect x="0" y="0" width="20" height="20" fill="blue"/>
        <text x="22" y="15" font-family="sans-serif" font-size="12">G</text></svg>"#;

    #[test]
    fn a_machine_without_fonts_still_gets_its_png() {
        let bare = Rasterizer { options: usvg::Options::default(), sans_family: None };
        let png = bare.png(SVG, Path::new("bare.png")).unwrap();
        let pixmap = tiny_skia::Pixmap::decode_png(&png).unwrap();
        assert_eq!((pixmap.width(), pixmap.height()), (80, 40));
        let blue = pixmap.pixel(10, 10).unwrap();
        assert_eq!((blue.red(), blue.green(), blue.blue()), (0, 0, 255));
    }

    #[test]
    fn system_fonts_set_the_text() {
        // The figures' PNGs need a sans-serif system font for their text; without one they are
        // drawn, but wordless. CI installs one (`.ci/run`: fonts-dejavu-core).
        let rasterizer = Rasterizer::new();
        let Some(family) = &rasterizer.sans_family else {
            panic!("no sans-serif system font: install one (Debian: apt-get install fonts-dejavu-core)")
        };
        assert!(!family.is_empty());
        let pixmap =
            tiny_skia::Pixmap::decode_png(&rasterizer.png(SVG, Path::new("text.png")).unwrap()).unwrap();
        let inked = (44..80).flat_map(|x| (0..40).map(move |y| (x, y))).any(|(x, y)| {
            let p = pixmap.pixel(x, y).unwrap();
            p.red() < 128 && p.blue() < 128
        });
        assert!(inked, "the letter G was drawn in {family}");
    }
}
