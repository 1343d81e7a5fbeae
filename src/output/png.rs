//! sRGB PNG output, 8 or 16 bits per channel, written row by row.
//!
//! [`PngRowWriter`] takes the image in bands of rows, top to bottom, so that a poster of
//! 30000×20000 pixels never has to exist in memory: it holds four rows at most (the filter
//! needs the row above), one IDAT chunk and the compressor's state. [`write_png`] and [`write_png16`]
//! hand a whole image to it in one call.
//!
//! The file's bytes depend on the pixels only, not on how the rows were grouped into calls:
//! every row goes to png's stream writer on its own, so the filter and the compressor see the
//! same sequence of calls whatever the caller's band height, and the stream writer is never
//! flushed before the end (a zlib flush would put a block boundary where the caller's band
//! ended).
//!
//! Settings: the fdeflate compressor (png's `Fast`, as `image`'s encoder used before) with the
//! Paeth filter on every row. Measured on 1920×1080 frames, release build, least wall time of
//! 11 writes to tmpfs (`encoder_settings_compared` below):
//!
//! | frame | before (`image`, adaptive) | rows, adaptive | rows, Paeth | rows, zlib 6 |
//! |---|---|---|---|---|
//! | lake render, 8-bit | 7.2 ms, 381.9 kB | 8.2 ms, 381.7 kB | 5.9 ms, 385.0 kB | 93 ms, 293.7 kB |
//! | Kodak 16 scaled up, 8-bit | 21.3 ms, 2.393 MB | 23.0 ms, 2.392 MB | 19.9 ms, 2.393 MB | 769 ms, 2.054 MB |
//! | gradient + noise, 8-bit | 16.5 ms, 3.817 MB | 19.4 ms, 3.817 MB | 17.5 ms, 4.029 MB | 267 ms, 3.715 MB |
//! | lake render, 16-bit | 49.8 ms, 4.852 MB | 33.7 ms, 4.859 MB | 29.9 ms, 4.868 MB | 635 ms, 1.864 MB |
//!
//! On the real frames Paeth alone comes within 1 % of the size of the adaptive filter, which
//! tries all five filters on every row; Up alone costs up to 2.8× in size (the lake), Sub up
//! to 9 %. zlib shrinks 16-bit files most, but at 20× the time. fdeflate in a stream has no fallback
//! to stored blocks: its fixed code spends up to 12 bits on a byte, so pure noise would come
//! out about 1.4× its raw samples; a rendered frame or a photo is far from that.

use super::{OutputError, temporary_beside};
use crate::composite::{DisplayImage, DisplayImage16};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Bytes per IDAT chunk. Each chunk costs 12 bytes of framing and one buffer of this size in
/// memory; png's default of 4 KiB spends 0.3 % on framing, 256 KiB spends 0.005 %.
const CHUNK_BYTES: usize = 256 * 1024;

/// The PNG specification's limit on width and height (2³¹ − 1).
const PNG_MAX_SIDE: u32 = i32::MAX as u32;

/// The compressor and the row filter; the module doc gives the measurements behind them.
const COMPRESSION: png::DeflateCompression = png::DeflateCompression::FdeflateUltraFast;
const FILTER: png::Filter = png::Filter::Paeth;

/// Writes an 8-bit RGB PNG of a whole image.
pub fn write_png(path: &Path, image: &DisplayImage) -> Result<(), OutputError> {
    let mut writer = PngRowWriter::create(path, image.width, image.height, 8)?;
    writer.write_rows(&image.rgb8)?;
    writer.finish()
}

/// Writes a 16-bit RGB PNG of a whole image.
pub fn write_png16(path: &Path, image: &DisplayImage16) -> Result<(), OutputError> {
    let mut writer = PngRowWriter::create(path, image.width, image.height, 16)?;
    writer.write_rows16(&image.rgb16)?;
    writer.finish()
}

/// An RGB PNG written in bands of rows, top to bottom, to a temporary beside the target and
/// renamed into place by [`finish`](Self::finish). Dropped unfinished (an error, a panic, an
/// abandoned render), it removes the temporary: no file is left, neither the target nor the
/// temporary.
pub struct PngRowWriter {
    /// `None` once finished; taken out to end the stream.
    stream: Option<png::StreamWriter<'static, LatchedFile>>,
    /// The same file as the stream's, kept to check for errors, flush and sync at the end.
    file: LatchedFile,
    /// `None` once renamed into place, so that `Drop` knows there is nothing to remove.
    temporary: Option<PathBuf>,
    path: PathBuf,
    width: u32,
    height: u32,
    bits: u8,
    rows_written: u32,
    /// A 16-bit row in PNG's big-endian order, reused from call to call.
    row_bytes: Vec<u8>,
}

impl PngRowWriter {
    /// Creates the temporary beside `path` and writes the PNG header. `bits` is 8 or 16 per
    /// channel; the rows then go to [`write_rows`](Self::write_rows) or
    /// [`write_rows16`](Self::write_rows16) respectively.
    pub fn create(path: &Path, width: u32, height: u32, bits: u8) -> Result<Self, OutputError> {
        Self::create_with(path, width, height, bits, COMPRESSION, FILTER)
    }

    /// [`create`](Self::create) with other encoder settings, for the measurements that chose
    /// them.
    fn create_with(
        path: &Path,
        width: u32,
        height: u32,
        bits: u8,
        compression: png::DeflateCompression,
        filter: png::Filter,
    ) -> Result<Self, OutputError> {
        let encode = |message: String| OutputError::Encode {
            path: path.to_owned(),
            message,
        };
        let depth = match bits {
            8 => png::BitDepth::Eight,
            16 => png::BitDepth::Sixteen,
            _ => return Err(encode(format!("{bits} bits per channel: must be 8 or 16"))),
        };
        // Checked here, before a file exists; png's encoder leaves the upper limit to readers.
        if width == 0 || height == 0 {
            return Err(encode(format!(
                "a {width}×{height} image: PNG needs at least one pixel"
            )));
        }
        if width > PNG_MAX_SIDE || height > PNG_MAX_SIDE {
            return Err(encode(format!(
                "a {width}×{height} image: PNG allows at most {PNG_MAX_SIDE} pixels a side"
            )));
        }
        let row_len = row_len(width, bits)
            .ok_or_else(|| encode(format!("a row of {width} pixels is too long to address")))?;
        let temporary = temporary_beside(path)?;
        let file = File::create(&temporary).map_err(|source| OutputError::Io {
            path: path.to_owned(),
            source,
        })?;
        // From here on, `Drop` removes the temporary if anything fails.
        let file = LatchedFile::new(file);
        let mut writer = PngRowWriter {
            stream: None,
            file: file.clone(),
            temporary: Some(temporary),
            path: path.to_owned(),
            width,
            height,
            bits,
            rows_written: 0,
            row_bytes: if bits == 16 { vec![0; row_len] } else { vec![] },
        };
        let mut encoder = png::Encoder::new(file, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(depth);
        encoder.set_deflate_compression(compression);
        encoder.set_filter(filter);
        let stream = encoder
            .write_header()
            .and_then(|header| header.into_stream_writer_with_size(CHUNK_BYTES))
            .map_err(|e| encode(e.to_string()))?;
        writer.stream = Some(stream);
        writer.check_file()?;
        Ok(writer)
    }

    /// The next whole rows of an 8-bit image: RGB, row-major, any number of rows. Refused,
    /// with nothing written, if the samples are not whole rows or go past the last row.
    pub fn write_rows(&mut self, samples: &[u8]) -> Result<(), OutputError> {
        self.check_rows(samples.len(), 8)?;
        for row in samples.chunks_exact(self.width as usize * 3) {
            self.write_row(row)?;
        }
        self.check_file()
    }

    /// The next whole rows of a 16-bit image: native `u16` codes, RGB, row-major, any number
    /// of rows (PNG stores them big-endian; this converts). Refused, with nothing written, as
    /// [`write_rows`](Self::write_rows).
    pub fn write_rows16(&mut self, samples: &[u16]) -> Result<(), OutputError> {
        self.check_rows(samples.len(), 16)?;
        let mut row_bytes = std::mem::take(&mut self.row_bytes);
        let mut result = Ok(());
        for row in samples.chunks_exact(self.width as usize * 3) {
            for (bytes, v) in row_bytes.chunks_exact_mut(2).zip(row) {
                bytes.copy_from_slice(&v.to_be_bytes());
            }
            result = self.write_row(&row_bytes);
            if result.is_err() {
                break;
            }
        }
        self.row_bytes = row_bytes;
        result?;
        self.check_file()
    }

    /// Ends the image stream, flushes and syncs the file (as `write_atomically` does) and
    /// renames it to the target. Fails, leaving no file, if rows are missing.
    pub fn finish(mut self) -> Result<(), OutputError> {
        if self.rows_written != self.height {
            return Err(self.encode(format!(
                "{} of {} rows written: the image is incomplete",
                self.rows_written, self.height
            )));
        }
        let stream = self.stream.take().expect("a writer is finished only once");
        // The stream writer writes the last IDAT chunk and IEND as it is dropped, after
        // `finish` returns, and would drop any error there: the file latches them instead.
        stream.finish().map_err(|e| self.encode(e.to_string()))?;
        self.check_file()?;
        let file = self.file.take().map_err(|source| self.io(source))?;
        file.sync_all().map_err(|source| self.io(source))?;
        let temporary = self.temporary.take().expect("present until renamed");
        if let Err(source) = std::fs::rename(&temporary, &self.path) {
            // Put back, so that `Drop` removes it.
            self.temporary = Some(temporary);
            return Err(self.io(source));
        }
        Ok(())
    }

    /// Checks that `len` samples of `bits` are whole rows that fit below the rows written so
    /// far.
    fn check_rows(&self, len: usize, bits: u8) -> Result<(), OutputError> {
        if bits != self.bits {
            return Err(self.encode(format!(
                "{bits}-bit rows given to a {}-bit image",
                self.bits
            )));
        }
        let row_samples = self.width as usize * 3;
        if !len.is_multiple_of(row_samples) {
            return Err(self.encode(format!(
                "{len} samples are not whole rows of {row_samples} ({} pixels × RGB)",
                self.width
            )));
        }
        let rows = len / row_samples;
        let left = self.height - self.rows_written;
        if rows > left as usize {
            return Err(self.encode(format!("{rows} rows given, {left} left of {}", self.height)));
        }
        Ok(())
    }

    /// One filtered and compressed row; always one row per call (see the module doc).
    fn write_row(&mut self, row: &[u8]) -> Result<(), OutputError> {
        let stream = self
            .stream
            .as_mut()
            .expect("rows are written before finish");
        if let Err(e) = stream.write_all(row) {
            return Err(self.encode(e.to_string()));
        }
        self.rows_written += 1;
        Ok(())
    }

    /// The first write error the file met, if any.
    fn check_file(&self) -> Result<(), OutputError> {
        match self.file.error() {
            Some(source) => Err(self.io(source)),
            None => Ok(()),
        }
    }

    fn encode(&self, message: String) -> OutputError {
        OutputError::Encode {
            path: self.path.clone(),
            message,
        }
    }

    fn io(&self, source: std::io::Error) -> OutputError {
        OutputError::Io {
            path: self.path.clone(),
            source,
        }
    }
}

impl Drop for PngRowWriter {
    fn drop(&mut self) {
        // The stream first: it still writes to the file as it goes.
        drop(self.stream.take());
        let _ = self.file.take();
        if let Some(temporary) = self.temporary.take() {
            let _ = std::fs::remove_file(temporary);
        }
    }
}

/// Bytes in one row of RGB at `bits` per channel, if addressable.
fn row_len(width: u32, bits: u8) -> Option<usize> {
    (width as usize).checked_mul(3 * usize::from(bits / 8))
}

/// The temporary file under png's stream writer, shared with [`PngRowWriter`]. The stream
/// writer ends its last chunk in its destructor, where it discards errors, and the fdeflate
/// compressor unwraps some of its writes; so this never fails a write: it keeps the first error
/// for [`PngRowWriter`] to report and discards what comes after it.
#[derive(Clone)]
struct LatchedFile(Arc<Mutex<Latched>>);

struct Latched {
    /// `None` once taken back to be synced and closed.
    file: Option<BufWriter<File>>,
    error: Option<std::io::Error>,
}

impl LatchedFile {
    fn new(file: File) -> Self {
        LatchedFile(Arc::new(Mutex::new(Latched {
            file: Some(BufWriter::new(file)),
            error: None,
        })))
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Latched> {
        // A panic while the lock was held cannot leave `Latched` half-updated: use it as is.
        self.0
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// The first error met, as a copy (the original stays latched).
    fn error(&self) -> Option<std::io::Error> {
        let latched = self.lock();
        let e = latched.error.as_ref()?;
        Some(std::io::Error::new(e.kind(), e.to_string()))
    }

    /// Flushes the buffer and hands back the file; an error met earlier wins. Either way
    /// the file is no longer held here (so that it can be removed on every system).
    fn take(&self) -> std::io::Result<File> {
        let mut latched = self.lock();
        let writer = latched.file.take();
        if let Some(e) = latched.error.take() {
            return Err(e);
        }
        let writer = writer.ok_or_else(|| std::io::Error::other("the file was already closed"))?;
        writer.into_inner().map_err(|e| e.into_error())
    }
}

impl Write for LatchedFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let mut latched = self.lock();
        let Latched { file, error } = &mut *latched;
        if error.is_none()
            && let Some(file) = file
            && let Err(e) = file.write_all(buf)
        {
            *error = Some(e);
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        let mut latched = self.lock();
        let Latched { file, error } = &mut *latched;
        if error.is_none()
            && let Some(file) = file
            && let Err(e) = file.flush()
        {
            *error = Some(e);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::ImageEncoder;
    use rand::{RngExt, SeedableRng};

    use crate::scratch_dir::ScratchDir;

    fn temp_dir(name: &str) -> ScratchDir {
        ScratchDir::new("png", name)
    }

    /// The names in `dir`, sorted: what a failed or abandoned write must not add to.
    fn listing(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    /// A smooth gradient with noise on it, like a rendered frame: the filters and the
    /// compressor have something to work on, and the noise keeps every row distinct. Codes of
    /// `max + 1` levels.
    fn picture(width: u32, height: u32, max: u32, seed: u64) -> Vec<u32> {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
        let mut samples = Vec::with_capacity((width * height * 3) as usize);
        for y in 0..height {
            for x in 0..width {
                for c in 0..3u32 {
                    let ramp = f64::from(x + 2 * y + 17 * c) / f64::from(width + 2 * height + 34);
                    let noise = rng.random::<f64>() * 0.05;
                    samples.push((((ramp + noise) * f64::from(max)) as u32).min(max));
                }
            }
        }
        samples
    }

    fn picture8(width: u32, height: u32, seed: u64) -> Vec<u8> {
        picture(width, height, 255, seed)
            .into_iter()
            .map(|v| v as u8)
            .collect()
    }

    fn picture16(width: u32, height: u32, seed: u64) -> Vec<u16> {
        picture(width, height, 65535, seed)
            .into_iter()
            .map(|v| v as u16)
            .collect()
    }

    /// Writes `samples` in bands of `band` rows.
    fn write_in_bands8(path: &Path, width: u32, height: u32, samples: &[u8], band: usize) {
        let mut writer = PngRowWriter::create(path, width, height, 8).unwrap();
        for rows in samples.chunks(band * width as usize * 3) {
            writer.write_rows(rows).unwrap();
        }
        writer.finish().unwrap();
    }

    fn write_in_bands16(path: &Path, width: u32, height: u32, samples: &[u16], band: usize) {
        let mut writer = PngRowWriter::create(path, width, height, 16).unwrap();
        for rows in samples.chunks(band * width as usize * 3) {
            writer.write_rows16(rows).unwrap();
        }
        writer.finish().unwrap();
    }

    #[test]
    fn eight_bit_rows_read_back_exactly() {
        let dir = temp_dir("round8");
        let (width, height) = (53, 41);
        let samples = picture8(width, height, 1);
        let target = dir.join("out.png");
        write_in_bands8(&target, width, height, &samples, 16);
        let back = image::open(&target).unwrap();
        assert_eq!(back.color(), image::ColorType::Rgb8);
        assert_eq!((back.width(), back.height()), (width, height));
        assert_eq!(back.to_rgb8().as_raw(), &samples);
        assert_eq!(listing(&dir), ["out.png"], "no temporary left");
    }

    #[test]
    fn sixteen_bit_rows_read_back_exactly() {
        let dir = temp_dir("round16");
        let (width, height) = (53, 41);
        let samples = picture16(width, height, 2);
        let target = dir.join("out16.png");
        write_in_bands16(&target, width, height, &samples, 16);
        let back = image::open(&target).unwrap();
        assert_eq!(back.color(), image::ColorType::Rgb16);
        assert_eq!(back.to_rgb16().as_raw(), &samples);
        // The byte order is PNG's big-endian, whatever the machine's: 0x1234 is stored 12 34.
        let image = DisplayImage16 {
            width: 2,
            height: 1,
            rgb16: vec![0, 1, 256, 65535, 32768, 0x1234],
        };
        write_png16(&target, &image).unwrap();
        let back = image::open(&target).unwrap().to_rgb16();
        assert_eq!(back.as_raw(), &image.rgb16);
    }

    #[test]
    fn the_bytes_do_not_depend_on_how_rows_are_grouped() {
        // 150 rows: bands of 16 and 64 end with a short band, as a renderer's last tile does.
        let dir = temp_dir("grouping");
        let (width, height) = (67, 150);
        let samples8 = picture8(width, height, 3);
        let samples16 = picture16(width, height, 4);
        for (bits, write) in [
            (
                8,
                &(|path: &Path, band| write_in_bands8(path, width, height, &samples8, band))
                    as &dyn Fn(&Path, usize),
            ),
            (16, &|path: &Path, band| {
                write_in_bands16(path, width, height, &samples16, band)
            }),
        ] {
            let files: Vec<Vec<u8>> = [1, 16, 64, height as usize]
                .into_iter()
                .map(|band| {
                    let path = dir.join(format!("{bits}-{band}.png"));
                    write(&path, band);
                    std::fs::read(&path).unwrap()
                })
                .collect();
            for (file, band) in files.iter().zip([1, 16, 64, height]).skip(1) {
                assert!(
                    file == &files[0],
                    "{bits} bits: bands of {band} rows differ"
                );
            }
        }
    }

    #[test]
    fn grouping_does_not_matter_with_zlib_either() {
        // The flate2 path (DEFLATE levels) keeps its own buffers; a flush per band would show
        // here as different bytes.
        let dir = temp_dir("grouping-zlib");
        let (width, height) = (67, 150);
        let samples = picture8(width, height, 5);
        let files: Vec<Vec<u8>> = [1, 16, height as usize]
            .into_iter()
            .map(|band| {
                let path = dir.join(format!("{band}.png"));
                let mut writer = PngRowWriter::create_with(
                    &path,
                    width,
                    height,
                    8,
                    png::DeflateCompression::Level(6),
                    png::Filter::Adaptive,
                )
                .unwrap();
                for rows in samples.chunks(band * width as usize * 3) {
                    writer.write_rows(rows).unwrap();
                }
                writer.finish().unwrap();
                std::fs::read(&path).unwrap()
            })
            .collect();
        assert!(files[1] == files[0] && files[2] == files[0]);
        let back = image::open(dir.join("1.png")).unwrap().to_rgb8();
        assert_eq!(back.as_raw(), &samples);
    }

    #[test]
    fn pixels_match_what_the_image_crates_encoder_wrote() {
        // The encoder write_png used before the row writer: the same image must decode to the
        // same pixels from both files.
        let dir = temp_dir("vs-image");
        let (width, height) = (61, 37);
        let samples8 = picture8(width, height, 6);
        let samples16 = picture16(width, height, 7);
        let ne16: Vec<u8> = samples16.iter().flat_map(|v| v.to_ne_bytes()).collect();
        for (bits, raw, colour) in [
            (8, &samples8, image::ExtendedColorType::Rgb8),
            (16, &ne16, image::ExtendedColorType::Rgb16),
        ] {
            let old = dir.join(format!("image-{bits}.png"));
            let mut file = BufWriter::new(File::create(&old).unwrap());
            image::codecs::png::PngEncoder::new(&mut file)
                .write_image(raw, width, height, colour)
                .unwrap();
            file.flush().unwrap();
            drop(file);
            let new = dir.join(format!("rows-{bits}.png"));
            if bits == 8 {
                write_png(
                    &new,
                    &DisplayImage {
                        width,
                        height,
                        rgb8: samples8.clone(),
                    },
                )
                .unwrap();
            } else {
                write_png16(
                    &new,
                    &DisplayImage16 {
                        width,
                        height,
                        rgb16: samples16.clone(),
                    },
                )
                .unwrap();
            }
            let (old, new) = (image::open(&old).unwrap(), image::open(&new).unwrap());
            assert_eq!(old.color(), new.color(), "{bits} bits");
            assert_eq!(old.as_bytes(), new.as_bytes(), "{bits} bits");
        }
    }

    #[test]
    fn too_many_rows_are_refused_and_leave_no_file() {
        let dir = temp_dir("too-many");
        let target = dir.join("out.png");
        let (width, height) = (5, 4);
        let samples = picture8(width, height + 1, 8);
        let row = width as usize * 3;
        let mut writer = PngRowWriter::create(&target, width, height, 8).unwrap();
        // One call past the end is refused whole, and nothing of it is written...
        assert!(writer.write_rows(&samples).is_err());
        // ...so the writer goes on from where it was; a later call past the end is refused too.
        writer.write_rows(&samples[..3 * row]).unwrap();
        let e = writer.write_rows(&samples[3 * row..]).unwrap_err();
        assert!(e.to_string().contains("2 rows given, 1 left of 4"), "{e}");
        drop(writer);
        assert!(listing(&dir).is_empty(), "{:?}", listing(&dir));
    }

    #[test]
    fn partial_rows_and_the_wrong_depth_are_refused() {
        let dir = temp_dir("partial");
        let target = dir.join("out.png");
        let mut writer = PngRowWriter::create(&target, 5, 4, 8).unwrap();
        let e = writer.write_rows(&[0; 16]).unwrap_err();
        assert!(e.to_string().contains("not whole rows of 15"), "{e}");
        assert!(
            writer.write_rows16(&[0; 15]).is_err(),
            "16-bit rows, 8-bit image"
        );
        let mut writer16 = PngRowWriter::create(&dir.join("out16.png"), 5, 4, 16).unwrap();
        assert!(
            writer16.write_rows(&[0; 15]).is_err(),
            "8-bit rows, 16-bit image"
        );
        assert!(writer16.write_rows16(&[0; 14]).is_err());
        drop((writer, writer16));
        assert!(listing(&dir).is_empty(), "{:?}", listing(&dir));
        assert!(PngRowWriter::create(&target, 5, 4, 12).is_err());
        assert!(PngRowWriter::create(&target, 0, 4, 8).is_err());
        assert!(PngRowWriter::create(&target, 5, 0, 16).is_err());
        assert!(PngRowWriter::create(&target, 1 << 31, 1, 8).is_err());
        assert!(listing(&dir).is_empty(), "refused before a file is made");
    }

    #[test]
    fn too_few_rows_fail_at_finish_and_leave_no_file() {
        let dir = temp_dir("too-few");
        let target = dir.join("out.png");
        // A file from an earlier run stays as it was.
        std::fs::write(&target, b"earlier").unwrap();
        let (width, height) = (5, 4);
        let samples = picture16(width, height, 9);
        let mut writer = PngRowWriter::create(&target, width, height, 16).unwrap();
        writer.write_rows16(&samples[..3 * 15]).unwrap();
        let e = writer.finish().unwrap_err();
        assert!(e.to_string().contains("3 of 4 rows written"), "{e}");
        assert!(e.to_string().contains("out.png"), "names the file: {e}");
        assert_eq!(listing(&dir), ["out.png"]);
        assert_eq!(std::fs::read(&target).unwrap(), b"earlier");
    }

    /// A renderer may hand the writer to the thread that finishes the last band: the shared
    /// file is an `Arc<Mutex<…>>` rather than an `Rc<RefCell<…>>` for this.
    #[test]
    fn the_writer_can_move_between_threads() {
        fn is_send<T: Send>() {}
        is_send::<PngRowWriter>();
        let dir = temp_dir("threads");
        let target = dir.join("out.png");
        let (width, height) = (9, 6);
        let samples = picture8(width, height, 13);
        let mut writer = PngRowWriter::create(&target, width, height, 8).unwrap();
        writer.write_rows(&samples[..27 * 3]).unwrap();
        std::thread::scope(|scope| {
            scope.spawn(|| {
                writer.write_rows(&samples[27 * 3..]).unwrap();
                writer.finish().unwrap();
            });
        });
        assert_eq!(image::open(&target).unwrap().to_rgb8().as_raw(), &samples);
    }

    #[test]
    fn an_abandoned_writer_leaves_no_file() {
        let dir = temp_dir("abandoned");
        let (width, height) = (64, 64);
        let samples = picture8(width, height, 10);
        // Abandoned before any row, half way, and with every row written but not finished.
        for rows in [0, 32, 64] {
            let mut writer = PngRowWriter::create(&dir.join("out.png"), width, height, 8).unwrap();
            assert!(
                !listing(&dir).is_empty(),
                "the temporary exists while writing"
            );
            writer
                .write_rows(&samples[..rows * width as usize * 3])
                .unwrap();
            drop(writer);
            assert!(listing(&dir).is_empty(), "{rows} rows: {:?}", listing(&dir));
        }
        // A panic while writing (a renderer's band failing) unwinds through the same drop.
        let path = dir.join("out.png");
        let result = std::panic::catch_unwind(|| {
            let mut writer = PngRowWriter::create(&path, width, height, 8).unwrap();
            writer.write_rows(&samples[..width as usize * 3]).unwrap();
            panic!("a band failed");
        });
        assert!(result.is_err());
        assert!(listing(&dir).is_empty(), "{:?}", listing(&dir));
    }

    #[test]
    fn a_missing_folder_is_named() {
        let dir = temp_dir("missing");
        let target = dir.join("no-such-folder").join("out.png");
        let e = PngRowWriter::create(&target, 2, 2, 8).err().unwrap();
        assert!(matches!(e, OutputError::Io { .. }));
        assert!(e.to_string().contains("no-such-folder"), "{e}");
        assert!(
            write_png(
                &target,
                &DisplayImage {
                    width: 1,
                    height: 1,
                    rgb8: vec![0; 3]
                }
            )
            .is_err()
        );
    }

    #[test]
    fn a_zero_size_image_is_refused_before_a_file_is_made() {
        let dir = temp_dir("zero");
        let target = dir.join("out.png");
        let bad = DisplayImage {
            width: 0,
            height: 0,
            rgb8: vec![],
        };
        assert!(write_png(&target, &bad).is_err());
        assert!(listing(&dir).is_empty());
        let good = DisplayImage {
            width: 2,
            height: 1,
            rgb8: vec![255, 0, 0, 0, 0, 255],
        };
        write_png(&target, &good).unwrap();
        let back = image::open(&target).unwrap().to_rgb8();
        assert_eq!(back.as_raw(), &good.rgb8);
    }

    /// Peak memory of a 16384×16384 8-bit poster written row by row from a generator, for
    /// `/usr/bin/time -f %M`: the image is 768 MiB of samples, so anything that kept it would
    /// show at once. Measured (release): 5.7 MB peak RSS, against 5.4 MB for the same binary
    /// running one small test; the file is 436 MB.
    #[test]
    #[ignore = "a measurement: writes a 16384² PNG to the temp folder"]
    fn a_poster_is_written_in_bounded_memory() {
        let dir = temp_dir("poster");
        let target = dir.join("poster.png");
        let side = 16384u32;
        let mut writer = PngRowWriter::create(&target, side, side, 8).unwrap();
        let mut row = vec![0u8; side as usize * 3];
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(11);
        for y in 0..side {
            for (x, rgb) in row.chunks_exact_mut(3).enumerate() {
                let noise = rng.random::<u32>();
                rgb[0] = ((x as u32 + y) / 128) as u8 ^ (noise & 7) as u8;
                rgb[1] = (y / 64) as u8 ^ ((noise >> 3) & 7) as u8;
                rgb[2] = (x / 64) as u8 ^ ((noise >> 6) & 7) as u8;
            }
            writer.write_rows(&row).unwrap();
        }
        writer.finish().unwrap();
        assert_eq!(image::image_dimensions(&target).unwrap(), (side, side));
        eprintln!(
            "poster: {} bytes",
            std::fs::metadata(&target).unwrap().len()
        );
    }

    /// Encoding time and size of 1920×1080 frames: `image`'s encoder as write_png used it
    /// (whole image, fdeflate, adaptive filter) against the row writer under several
    /// settings. Frames: a gradient with noise, and the PNGs named in
    /// `AQUATINT_PNG_SAMPLES` (colon-separated; smaller ones are scaled up to 1080p). Prints
    /// the best of 11 writes of each (the least disturbed by other work on the machine);
    /// asserts only that every file decodes to the frame.
    #[test]
    #[ignore = "a measurement: prints times, run it in a release build"]
    fn encoder_settings_compared() {
        use png::DeflateCompression::{FdeflateUltraFast, Level, NoCompression};
        let dir = temp_dir("settings");
        let (width, height) = (1920, 1080);
        let mut frames = vec![(
            "gradient+noise 8-bit".to_owned(),
            image::DynamicImage::ImageRgb8(
                image::RgbImage::from_raw(width, height, picture8(width, height, 12)).unwrap(),
            ),
        )];
        for path in std::env::var("AQUATINT_PNG_SAMPLES")
            .unwrap_or_default()
            .split(':')
            .filter(|p| !p.is_empty())
        {
            let mut frame = image::open(path).unwrap();
            if (frame.width(), frame.height()) != (width, height) {
                frame = frame.resize_exact(width, height, image::imageops::FilterType::CatmullRom);
            }
            frames.push((path.to_owned(), frame));
        }
        let settings = [
            (
                "rows: fdeflate, adaptive",
                FdeflateUltraFast,
                png::Filter::Adaptive,
            ),
            ("rows: fdeflate, up", FdeflateUltraFast, png::Filter::Up),
            (
                "rows: fdeflate, paeth",
                FdeflateUltraFast,
                png::Filter::Paeth,
            ),
            ("rows: fdeflate, sub", FdeflateUltraFast, png::Filter::Sub),
            ("rows: zlib 1, adaptive", Level(1), png::Filter::Adaptive),
            ("rows: zlib 6, adaptive", Level(6), png::Filter::Adaptive),
            ("rows: stored", NoCompression, png::Filter::NoFilter),
        ];
        let path = dir.join("frame.png");
        for (name, frame) in &frames {
            let bits = if frame.color().bytes_per_pixel() > 3 {
                16
            } else {
                8
            };
            let (rgb8, rgb16) = (frame.to_rgb8(), frame.to_rgb16());
            // (CPU, wall) in ms, each the least of 11 writes.
            let best_of_11 = |write: &dyn Fn()| {
                (0..11)
                    .map(|_| {
                        let (cpu, wall) = (thread_cpu_ms(), std::time::Instant::now());
                        write();
                        let wall = wall.elapsed().as_secs_f64() * 1e3;
                        (
                            thread_cpu_ms().zip(cpu).map_or(f64::NAN, |(b, a)| b - a),
                            wall,
                        )
                    })
                    .fold((f64::INFINITY, f64::INFINITY), |(c, w), (cpu, wall)| {
                        (c.min(cpu), w.min(wall))
                    })
            };
            let check = || {
                let back = image::open(&path).unwrap();
                if bits == 8 {
                    assert_eq!(back.to_rgb8().as_raw(), rgb8.as_raw(), "{name}");
                } else {
                    assert_eq!(back.to_rgb16().as_raw(), rgb16.as_raw(), "{name}");
                }
                std::fs::metadata(&path).unwrap().len()
            };
            eprintln!("{name} ({bits}-bit):");
            let ms = best_of_11(&|| {
                super::super::write_atomically(&path, |w| {
                    let encoder = image::codecs::png::PngEncoder::new(w);
                    if bits == 8 {
                        encoder.write_image(
                            rgb8.as_raw(),
                            width,
                            height,
                            image::ExtendedColorType::Rgb8,
                        )
                    } else {
                        let ne: Vec<u8> = rgb16.iter().flat_map(|v| v.to_ne_bytes()).collect();
                        encoder.write_image(&ne, width, height, image::ExtendedColorType::Rgb16)
                    }
                    .map_err(|e| e.to_string())
                })
                .unwrap()
            });
            eprintln!(
                "  {:<28} {:7.1} ms CPU {:7.1} ms wall {:>10} bytes",
                "image's PngEncoder (before)",
                ms.0,
                ms.1,
                check()
            );
            for (setting, compression, filter) in settings {
                let ms = best_of_11(&|| {
                    let mut writer =
                        PngRowWriter::create_with(&path, width, height, bits, compression, filter)
                            .unwrap();
                    // Bands of 16 rows, as a tiled renderer would hand them over.
                    if bits == 8 {
                        for band in rgb8.as_raw().chunks(16 * width as usize * 3) {
                            writer.write_rows(band).unwrap();
                        }
                    } else {
                        for band in rgb16.as_raw().chunks(16 * width as usize * 3) {
                            writer.write_rows16(band).unwrap();
                        }
                    }
                    writer.finish().unwrap();
                });
                eprintln!(
                    "  {setting:<28} {:7.1} ms CPU {:7.1} ms wall {:>10} bytes",
                    ms.0,
                    ms.1,
                    check()
                );
            }
        }
    }

    /// CPU time of the calling thread, from Linux's schedstat (the machine's other work does
    /// not count in it, as it does in wall time); `None` elsewhere.
    fn thread_cpu_ms() -> Option<f64> {
        let stat = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
        let ns: f64 = stat.split_whitespace().next()?.parse().ok()?;
        Some(ns / 1e6)
    }
}
