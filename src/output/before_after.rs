//! The before/after page for a planning board: the photo and the montage stacked, with a
//! slider that uncovers the montage over the photo. One self-contained HTML file: no
//! script or style from the network; the two images are referenced by relative path (kept
//! beside the page) so that the page stays small and the images open on their own.

use super::{OutputError, write_atomically};
use std::path::Path;

/// What the page shows.
pub struct BeforeAfter<'a> {
    pub title: &'a str,
    /// The photo and the montage, as URLs relative to the page.
    pub before_src: &'a str,
    pub after_src: &'a str,
    pub width: u32,
    pub height: u32,
    /// Lines printed under the images (the exposure match, the inputs' hashes, …).
    pub notes: &'a [String],
}

/// Escapes text for HTML content and attribute values.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&#39;")
}

/// The page's HTML.
pub fn before_after_html(page: &BeforeAfter) -> String {
    let notes: String = page
        .notes
        .iter()
        .map(|n| format!("<li>{}</li>\n", escape(n)))
        .collect();
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
body {{ font-family: sans-serif; margin: 1em; background: #222; color: #eee; }}
.compare {{ position: relative; max-width: 100%; width: {width}px; aspect-ratio: {width} / {height}; }}
.compare img {{ position: absolute; top: 0; left: 0; width: 100%; height: 100%; display: block; }}
#after {{ clip-path: inset(0 0 0 50%); }}
#divider {{ position: absolute; top: 0; bottom: 0; left: 50%; width: 2px; background: #fff; pointer-events: none; }}
#slider {{ width: 100%; max-width: {width}px; margin-top: 0.5em; }}
.labels {{ display: flex; justify-content: space-between; max-width: {width}px; }}
</style>
</head>
<body>
<h1>{title}</h1>
<div class="compare">
<img id="before" src="{before}" alt="before: the site photo" width="{width}" height="{height}">
<img id="after" src="{after}" alt="after: the montage" width="{width}" height="{height}">
<div id="divider"></div>
</div>
<input type="range" id="slider" min="0" max="100" value="50" step="0.1" aria-label="before / after">
<div class="labels"><span>before (photo)</span><span>after (montage)</span></div>
<ul>
{notes}</ul>
<script>
// The montage shows right of the slider's position, the photo left of it.
const slider = document.getElementById("slider");
const after = document.getElementById("after");
const divider = document.getElementById("divider");
function place() {{
  after.style.clipPath = "inset(0 0 0 " + slider.value + "%)";
  divider.style.left = slider.value + "%";
}}
slider.addEventListener("input", place);
place();
</script>
</body>
</html>
"#,
        title = escape(page.title),
        width = page.width,
        height = page.height,
        before = escape(page.before_src),
        after = escape(page.after_src),
    )
}

/// Writes the page atomically.
pub fn write_before_after(path: &Path, page: &BeforeAfter) -> Result<(), OutputError> {
    let html = before_after_html(page);
    write_atomically(path, |w| {
        use std::io::Write;
        w.write_all(html.as_bytes()).map_err(|e| e.to_string())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_references_both_images_and_has_the_slider() {
        let notes = vec!["exposure <matched> & fine".to_owned()];
        let html = before_after_html(&BeforeAfter {
            title: "Pier \"B\"",
            before_src: "photos/site.jpg",
            after_src: "montage.png",
            width: 640,
            height: 480,
            notes: &notes,
        });
        assert!(html.contains(r#"src="photos/site.jpg""#));
        assert!(html.contains(r#"src="montage.png""#));
        assert!(html.contains(r#"<input type="range" id="slider""#));
        assert!(html.contains("Pier &quot;B&quot;"));
        assert!(html.contains("exposure &lt;matched&gt; &amp; fine"));
        // Nothing from the network.
        assert!(!html.contains("http://") && !html.contains("https://") && !html.contains("//cdn"));
    }
}
