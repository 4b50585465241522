//! PNG in and out: a picture's PNG with its metadata in an iTXt chunk, written as rows arrive
//! or whole; its metadata read back with the whole file checked; a preview read a row at a
//! time.

use std::io::Write;
use std::path::Path;

use image::RgbaImage;

use super::metadata::{METADATA_KEYWORD, Metadata, PictureError, PngError, metadata_json};
use super::preview::Preview;
use crate::limits::MAX_METADATA_BYTES;

/// A PNG writer for an RGBA image of `width`×`height` whose header carries `metadata`.
pub(super) fn png_writer<W: Write>(
    out: W,
    width: u32,
    height: u32,
    metadata: &Metadata,
) -> Result<::png::Writer<W>, PngError> {
    let mut encoder = ::png::Encoder::new(out, width, height);
    encoder.set_color(::png::ColorType::Rgba);
    encoder.set_depth(::png::BitDepth::Eight);
    encoder.set_compression(::png::Compression::Fast);
    encoder.add_itxt_chunk(METADATA_KEYWORD.to_string(), metadata_json(metadata)?)?;
    Ok(encoder.write_header()?)
}

/// A finished picture as PNG bytes, with its metadata.
pub fn png_bytes(image: &RgbaImage, metadata: &Metadata) -> Result<Vec<u8>, PngError> {
    let mut bytes = Vec::new();
    let mut writer = png_writer(&mut bytes, image.width(), image.height(), metadata)?;
    writer.write_image_data(image.as_raw())?;
    writer.finish()?;
    Ok(bytes)
}

/// A preview of a capture's PNG (RGBA, 8 bits), fitted in `max`×`max`, read a row at a time.
pub fn preview_from_file(path: &Path, max: u32) -> Result<RgbaImage, PictureError> {
    let error = |message: String| PictureError::File {
        path: path.display().to_string(),
        message,
    };
    let file = crate::limits::open_file(path).map_err(|e| error(format!("cannot read it: {e}")))?;
    let mut reader = ::png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .map_err(|e| error(format!("not a readable PNG ({e})")))?;
    let info = reader.info();
    if info.color_type != ::png::ColorType::Rgba || info.bit_depth != ::png::BitDepth::Eight {
        return Err(error("not an RGBA capture".into()));
    }
    let mut preview = Preview::new(info.width, info.height, max);
    while let Some(row) = reader
        .next_row()
        .map_err(|e| error(format!("the PNG is truncated or damaged ({e})")))?
    {
        preview.push(row.data());
    }
    Ok(preview.image)
}

/// The text of a PNG's metadata chunk, the whole file read through.
pub(super) fn png_metadata_text(
    reader: impl std::io::BufRead + std::io::Seek,
    name: &str,
) -> Result<String, PictureError> {
    let error = |message: String| PictureError::File {
        path: name.to_string(),
        message,
    };
    // The decoder holds a text chunk more than once while it reads it; the text's own size is
    // checked against the limit below, with a message that states it.
    let mut decoder = ::png::Decoder::new_with_limits(
        reader,
        ::png::Limits {
            bytes: 3 * MAX_METADATA_BYTES + (1 << 20),
        },
    );
    decoder.set_ignore_text_chunk(false);
    let too_large = || {
        error(format!(
            "its metadata is larger than {} MiB",
            MAX_METADATA_BYTES >> 20
        ))
    };
    let mut reader = decoder.read_info().map_err(|e| match e {
        ::png::DecodingError::LimitsExceeded => too_large(),
        other => error(format!("not a readable PNG ({other})")),
    })?;
    let chunk = reader
        .info()
        .utf8_text
        .iter()
        .find(|c| c.keyword == METADATA_KEYWORD)
        .cloned();
    // The image data must be whole too: read it through, a row at a time.
    loop {
        match reader.next_row() {
            Ok(Some(_)) => {}
            Ok(None) => break,
            Err(e) => return Err(error(format!("the PNG is truncated or damaged ({e})"))),
        }
    }
    let mut chunk = chunk.ok_or_else(|| {
        error("not a lightbench capture: it carries no lightbench metadata".into())
    })?;
    // A compressed chunk is inflated with a cap: a small file must not take gigabytes.
    chunk
        .decompress_text_with_limit(MAX_METADATA_BYTES)
        .map_err(|e| match e {
            // png names running out of its cap only in the message ("Out of decompression
            // space"): its error kinds are private.
            ::png::DecodingError::Format(_) if e.to_string().contains("space") => too_large(),
            other => error(format!("unreadable metadata ({other})")),
        })?;
    let text = chunk
        .get_text()
        .map_err(|e| error(format!("unreadable metadata ({e})")))?;
    if text.len() > MAX_METADATA_BYTES {
        return Err(too_large());
    }
    Ok(text)
}
