//! EXR captures: a capture's radiance (after exposure, before tone mapping, in the working
//! colour space, alpha premultiplied as EXR files keep it) written a block of 16 lines at a
//! time as they are rendered, ZIP compressed (lossless), with the picture's metadata in a
//! string attribute `lightbench`; and that attribute read back, with bounded reads.

use std::io::{BufRead, Read, Seek, SeekFrom, Write};

use exr::block::UncompressedBlock;
use exr::block::writer::ChunksWriter;
use exr::compression::Compression;
use exr::math::Vec2;
use exr::meta::attribute::{AttributeValue, ChannelDescription, Chromaticities, LineOrder};
use exr::meta::attribute::{SampleType, Text};
use exr::meta::header::Header;
use exr::meta::{BlockDescription, MetaData};

use half::f16;

use super::METADATA_KEYWORD;
use crate::output::ExrFloat;

/// The first four bytes of every OpenEXR file.
pub const MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];

/// The lines of one ZIP block.
const BLOCK_LINES: usize = 16;

/// The channels in the order EXR stores them (by name), as indices into RGBA.
const CHANNELS: [(&str, usize); 4] = [("A", 3), ("B", 2), ("G", 1), ("R", 0)];

/// The header of a `width`×`height` RGBA image of `float`s carrying `json`. The primaries are
/// sRGB's (Rec. 709, D65): a linear capture's values are linear sRGB.
fn header(width: u32, height: u32, float: ExrFloat, json: &str) -> Header {
    let sample = match float {
        ExrFloat::Half => SampleType::F16,
        ExrFloat::Full => SampleType::F32,
    };
    let channels = CHANNELS
        .iter()
        .map(|(name, _)| ChannelDescription::new(*name, sample, false))
        .collect();
    let mut header = Header::new(
        Text::from(METADATA_KEYWORD),
        (width as usize, height as usize),
        channels,
    )
    .with_encoding(
        Compression::ZIP16,
        BlockDescription::ScanLines,
        LineOrder::Increasing,
    );
    // One image: no layer name.
    header.own_attributes.layer_name = None;
    header.shared_attributes.chromaticities = Some(Chromaticities {
        red: Vec2(0.64, 0.33),
        green: Vec2(0.30, 0.60),
        blue: Vec2(0.15, 0.06),
        white: Vec2(0.3127, 0.3290),
    });
    // UTF-8 bytes: an EXR string is bytes, and the reader here takes them as UTF-8.
    header.own_attributes.other.insert(
        Text::from(METADATA_KEYWORD),
        AttributeValue::Text(Text::from_bytes_unchecked(json.as_bytes().into())),
    );
    header
}

/// Writes an EXR of `width`×`height` to `out`: `produce` hands rows of premultiplied RGBA
/// half floats, top to bottom, to the function it is given, until every row has come. An error of
/// `produce`'s stops the writing and is returned as it is; the file is then incomplete (the
/// caller throws it away).
pub(super) fn write<W: Write + Seek, E>(
    out: W,
    [width, height]: [u32; 2],
    float: ExrFloat,
    json: &str,
    produce: impl FnOnce(&mut dyn FnMut(&[f16]) -> Result<(), E>) -> Result<(), E>,
    encode_error: impl Fn(String) -> E,
) -> Result<(), E> {
    let headers = std::iter::once(header(width, height, float, json)).collect();
    let mut failure = None;
    let written = exr::block::write(out, headers, true, |meta, chunks| {
        let mut lines = Lines {
            width: width as usize,
            float,
            y: 0,
            pending: Vec::new(),
        };
        let produced = produce(&mut |rows| {
            lines
                .push(rows, &meta, chunks)
                .map_err(|e| encode_error(e.to_string()))
        });
        match produced {
            Ok(()) => lines.flush(&meta, chunks),
            Err(e) => {
                failure = Some(e);
                Err(exr::error::Error::Aborted)
            }
        }
    });
    match (failure, written) {
        (Some(e), _) => Err(e),
        (None, Ok(())) => Ok(()),
        (None, Err(e)) => Err(encode_error(e.to_string())),
    }
}

/// Rows waiting for a whole block (fewer than 16), and where the next block starts.
struct Lines {
    width: usize,
    float: ExrFloat,
    y: usize,
    pending: Vec<f16>,
}

impl Lines {
    /// Takes rows, writing every whole block they complete; only what is left of a block is
    /// kept (a band is never copied whole).
    fn push<W: ChunksWriter>(
        &mut self,
        mut rows: &[f16],
        meta: &MetaData,
        chunks: &mut W,
    ) -> exr::error::UnitResult {
        let block = self.width * 4 * BLOCK_LINES;
        if !self.pending.is_empty() {
            let take = (block - self.pending.len()).min(rows.len());
            self.pending.extend_from_slice(&rows[..take]);
            rows = &rows[take..];
            if self.pending.len() < block {
                return Ok(());
            }
            let full = std::mem::take(&mut self.pending);
            self.write_block(&full, meta, chunks)?;
        }
        let mut blocks = rows.chunks_exact(block);
        for whole in &mut blocks {
            self.write_block(whole, meta, chunks)?;
        }
        self.pending.extend_from_slice(blocks.remainder());
        Ok(())
    }

    /// Writes the rows left (the last block, shorter than 16 lines).
    fn flush<W: ChunksWriter>(
        &mut self,
        meta: &MetaData,
        chunks: &mut W,
    ) -> exr::error::UnitResult {
        let rest = std::mem::take(&mut self.pending);
        if !rest.is_empty() {
            self.write_block(&rest, meta, chunks)?;
        }
        Ok(())
    }

    /// Writes `rows` (whole rows) as the block at line `y`.
    fn write_block<W: ChunksWriter>(
        &mut self,
        rows: &[f16],
        meta: &MetaData,
        chunks: &mut W,
    ) -> exr::error::UnitResult {
        let lines = rows.len() / (self.width * 4);
        let size = match self.float {
            ExrFloat::Half => 2,
            ExrFloat::Full => 4,
        };
        // Line by line, channel by channel, in native byte order (the crate's convention).
        let mut data = Vec::with_capacity(rows.len() * size);
        for line in rows.chunks_exact(self.width * 4) {
            for (_, channel) in CHANNELS {
                for pixel in line.chunks_exact(4) {
                    let value = pixel[channel];
                    match self.float {
                        ExrFloat::Half => data.extend_from_slice(&value.to_ne_bytes()),
                        ExrFloat::Full => data.extend_from_slice(&value.to_f32().to_ne_bytes()),
                    }
                }
            }
        }
        let block = UncompressedBlock {
            index: exr::block::BlockIndex {
                layer: 0,
                pixel_position: Vec2(0, self.y),
                pixel_size: Vec2(self.width, lines),
                level: Vec2(0, 0),
            },
            data,
        };
        let chunk = block.compress_to_chunk(&meta.headers)?;
        chunks.write_chunk(self.y / BLOCK_LINES, chunk)?;
        self.y += lines;
        Ok(())
    }
}

/// The text of the `lightbench` attribute of an EXR's header, at most `limit` bytes; each
/// other attribute is skipped without being read into memory. The header must be a single
/// part's, and the file must be complete (every block's place in the offset table, within
/// the file).
pub(super) fn metadata_text(
    mut reader: impl BufRead + Seek,
    limit: usize,
) -> Result<String, MetadataError> {
    let mut magic = [0; 4];
    reader.read_exact(&mut magic).map_err(truncated)?;
    if magic != MAGIC {
        return Err(MetadataError::Damaged("not an OpenEXR file".into()));
    }
    let version = read_u32(&mut reader)?;
    // Bit 12: several parts; bit 11: deep data. lightbench writes neither.
    if version & 0xff != 2 || version & 0x1800 != 0 {
        return Err(MetadataError::Damaged(
            "an OpenEXR file of a kind lightbench does not write (several parts or deep data)"
                .into(),
        ));
    }
    let mut text = None;
    let mut lines = None;
    let mut compression = None;
    loop {
        let name = read_name(&mut reader)?;
        if name.is_empty() {
            break;
        }
        let kind = read_name(&mut reader)?;
        let size = read_u32(&mut reader)? as u64;
        match (name.as_str(), kind.as_str()) {
            (METADATA_KEYWORD, "string") => {
                if size > limit as u64 {
                    return Err(MetadataError::TooLarge);
                }
                let mut bytes = vec![0; size as usize];
                reader.read_exact(&mut bytes).map_err(truncated)?;
                text = Some(String::from_utf8(bytes).map_err(|_| {
                    MetadataError::Damaged("its lightbench metadata is not UTF-8 text".into())
                })?);
            }
            ("compression", "compression") if size == 1 => {
                let mut byte = [0; 1];
                reader.read_exact(&mut byte).map_err(truncated)?;
                compression = Some(byte[0]);
            }
            ("dataWindow", "box2i") if size == 16 => {
                let mut window = [0i32; 4];
                for v in &mut window {
                    *v = read_u32(&mut reader)? as i32;
                }
                lines = Some((window[3] as i64 - window[1] as i64 + 1).max(0) as u64);
            }
            _ => {
                let skipped = std::io::copy(&mut (&mut reader).take(size), &mut std::io::sink())
                    .map_err(truncated)?;
                if skipped != size {
                    return Err(cut_short());
                }
            }
        }
    }
    let text = text.ok_or(MetadataError::NotACapture)?;
    // Tiles (another tool's): their table is not counted here.
    if version & 0x200 != 0 {
        return Ok(text);
    }
    // The offset table: one place for each block of lines, each inside the file. A file whose
    // writing stopped part way has zeros there.
    let lines = lines.ok_or_else(|| MetadataError::Damaged("it has no data window".into()))?;
    let blocks = lines.div_ceil(lines_per_block(compression.unwrap_or(0)));
    let table_end = reader.stream_position().map_err(truncated)? + 8 * blocks;
    let file_end = reader.seek(SeekFrom::End(0)).map_err(truncated)?;
    if table_end > file_end {
        return Err(cut_short());
    }
    reader
        .seek(SeekFrom::Start(table_end - 8 * blocks))
        .map_err(truncated)?;
    let mut last = 0;
    for _ in 0..blocks {
        let mut offset = [0; 8];
        reader.read_exact(&mut offset).map_err(truncated)?;
        let offset = u64::from_le_bytes(offset);
        if offset < table_end || offset.saturating_add(8) > file_end {
            return Err(cut_short());
        }
        last = last.max(offset);
    }
    // The block written last (a block's line and size, then its bytes) ends inside the file.
    if blocks > 0 {
        reader.seek(SeekFrom::Start(last + 4)).map_err(truncated)?;
        if last + 8 + read_u32(&mut reader)? as u64 > file_end {
            return Err(cut_short());
        }
    }
    Ok(text)
}

/// Why an EXR's metadata cannot be read.
#[derive(Debug)]
pub(super) enum MetadataError {
    NotACapture,
    TooLarge,
    Damaged(String),
}

/// The lines of a block of scan lines under OpenEXR's compression number `compression`
/// (lightbench writes ZIP, 16; another tool may have saved the file again with another).
fn lines_per_block(compression: u8) -> u64 {
    match compression {
        // None, RLE, ZIPS.
        0..=2 => 1,
        // ZIP, PXR24.
        3 | 5 => 16,
        // DWAB, HTJ2K256.
        9 | 10 => 256,
        // PIZ, B44, B44A, DWAA, HTJ2K32, and any later: 32.
        _ => 32,
    }
}

fn cut_short() -> MetadataError {
    MetadataError::Damaged("the EXR is truncated or damaged (it ends before its last block)".into())
}

fn truncated(e: std::io::Error) -> MetadataError {
    MetadataError::Damaged(format!("the EXR is truncated or damaged ({e})"))
}

fn read_u32(reader: &mut impl BufRead) -> Result<u32, MetadataError> {
    let mut bytes = [0; 4];
    reader.read_exact(&mut bytes).map_err(truncated)?;
    Ok(u32::from_le_bytes(bytes))
}

/// A null-terminated attribute name or type: at most 255 bytes (OpenEXR's long names).
fn read_name(reader: &mut impl BufRead) -> Result<String, MetadataError> {
    let mut bytes = Vec::new();
    (&mut *reader)
        .take(256)
        .read_until(0, &mut bytes)
        .map_err(truncated)?;
    if bytes.pop() != Some(0) {
        return Err(MetadataError::Damaged(
            "the EXR header is truncated or damaged".into(),
        ));
    }
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}
