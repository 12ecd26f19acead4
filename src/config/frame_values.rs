//! The values a user types for a frame, on the command line (`--size`,
//! `--time`, `--mouse`) and in the browser page's URL (`time`, `mouse`):
//! parsed in one place, so both accept and refuse the same text with the
//! same message.

/// Text that is not the frame value it should be.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FrameValueError {
    #[error("`{0}` is not a size: write WIDTHxHEIGHT in pixels, for example 1000x563")]
    NotASize(String),
    #[error("`{0}` has no area: width and height must each be at least 1")]
    NoArea(String),
    #[error("`{0}` is not a mouse position: write X,Y (or X,Y,Z,W) in pixels, for example 300,200")]
    NotAMousePosition(String),
    #[error("`{0}` is not a time: write seconds as a number, for example 12.5")]
    NotATime(String),
}

/// The original page's canvas: the window's size and the frames' of
/// `render` and `record` unless `--size` says otherwise.
pub const DEFAULT_FRAME_SIZE: (u32, u32) = (1000, 563);

/// [`DEFAULT_FRAME_SIZE`] as `--size` writes it, for the command line's
/// defaults.
pub fn default_size_text() -> &'static str {
    static TEXT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    TEXT.get_or_init(|| format!("{}x{}", DEFAULT_FRAME_SIZE.0, DEFAULT_FRAME_SIZE.1))
}

/// `WIDTHxHEIGHT` in pixels, both at least 1.
pub fn parse_size(text: &str) -> Result<(u32, u32), FrameValueError> {
    let bad = || FrameValueError::NotASize(text.to_string());
    let (width, height) = text.split_once(['x', 'X', '×']).ok_or_else(bad)?;
    let width: u32 = width.trim().parse().map_err(|_| bad())?;
    let height: u32 = height.trim().parse().map_err(|_| bad())?;
    if width == 0 || height == 0 {
        return Err(FrameValueError::NoArea(text.to_string()));
    }
    Ok((width, height))
}

/// Shadertoy's `iMouse` as `X,Y` (z and w 0) or `X,Y,Z,W`, in pixels.
pub fn parse_mouse(text: &str) -> Result<[f32; 4], FrameValueError> {
    let bad = || FrameValueError::NotAMousePosition(text.to_string());
    let values: Vec<f32> =
        text.split(',').map(|part| part.trim().parse::<f32>().map_err(|_| bad())).collect::<Result<_, _>>()?;
    if values.iter().any(|value| !value.is_finite()) {
        return Err(bad());
    }
    match values[..] {
        [x, y] => Ok([x, y, 0.0, 0.0]),
        [x, y, z, w] => Ok([x, y, z, w]),
        _ => Err(bad()),
    }
}

/// Seconds of animation time, any finite number.
pub fn parse_time(text: &str) -> Result<f64, FrameValueError> {
    match text.trim().parse::<f64>() {
        Ok(time) if time.is_finite() => Ok(time),
        _ => Err(FrameValueError::NotATime(text.to_string())),
    }
}
