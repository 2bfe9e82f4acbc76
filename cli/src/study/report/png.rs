//! SVG → PNG for the report's figures, by the `resvg` crate (feature `png`, on by default)
//! with the system's fonts (DejaVu Sans on Debian; any sans-serif otherwise). Without the
//! feature [`AVAILABLE`] is false and the report writes SVG only.

use std::path::Path;

/// Whether this build can write PNG.
pub const AVAILABLE: bool = cfg!(feature = "png");

/// Renders `svg` at 2× its size into the PNG file `path`.
#[cfg(feature = "png")]
pub fn svg_to_png(svg: &str, path: &Path) -> Result<(), String> {
    render(svg, 2.0)?
        .save_png(path)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Renders `svg` at `scale` times its size.
#[cfg(feature = "png")]
pub fn render(svg: &str, scale: f32) -> Result<resvg::tiny_skia::Pixmap, String> {
    use resvg::{tiny_skia, usvg};
    use std::sync::OnceLock;
    static FONTS: OnceLock<std::sync::Arc<usvg::fontdb::Database>> = OnceLock::new();
    let fonts = FONTS.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_system_fonts();
        db.set_sans_serif_family("DejaVu Sans");
        std::sync::Arc::new(db)
    });
    let opt = usvg::Options {
        fontdb: fonts.clone(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &opt).map_err(|e| format!("invalid SVG: {e}"))?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or("empty SVG")?;
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).ok_or("empty SVG")?;
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    Ok(pixmap)
}

/// Without the `png` feature: always an error.
#[cfg(not(feature = "png"))]
pub fn svg_to_png(_svg: &str, path: &Path) -> Result<(), String> {
    Err(format!(
        "cannot write {}: built without the png feature",
        path.display()
    ))
}
