//! Reading the files: a JSON value tree of our own (keys in file order), the context that names a file
//! and collects warnings, and the readers of each kind of value (with the original's quirks).

use super::*;

pub(super) fn string(cx: &mut Ctx, key: &str, v: &Json) -> Result<String> {
    match v {
        Json::Str(s) => Ok(s.clone()),
        other => Err(cx.wrong_type(key, "a string", other.describe())),
    }
}

pub(super) fn boolean(cx: &mut Ctx, key: &str, v: &Json) -> Result<bool> {
    match v {
        Json::Bool(b) => Ok(*b),
        Json::Str(s) if s.trim().eq_ignore_ascii_case("true") => Ok(true),
        Json::Str(s) if s.trim().eq_ignore_ascii_case("false") => Ok(false),
        Json::Str(s) => Err(cx.wrong_type(key, "a boolean", format!("the string {s:?}"))),
        other => Err(cx.wrong_type(key, "a boolean", other.describe())),
    }
}

pub(super) fn number(cx: &mut Ctx, key: &str, v: &Json) -> Result<f32> {
    let value = number_f64(cx, key, v)?;
    if value.abs() > f64::from(f32::MAX) {
        return Err(cx.invalid(key, format!("is {value:e}, outside the f32 range")));
    }
    Ok(value as f32)
}

/// A finite number, kept in f64 (world positions far from the origin).
pub(super) fn number_f64(cx: &mut Ctx, key: &str, v: &Json) -> Result<f64> {
    let value = match v {
        Json::Num(n) => *n,
        Json::Str(s) => {
            let n = parse_cs_float(s)
                .ok_or_else(|| cx.wrong_type(key, "a number", format!("the string {s:?}")))?;
            cx.warn(format!("`{key}` is a number written as a string ({s:?})"));
            n
        }
        other => return Err(cx.wrong_type(key, "a number", other.describe())),
    };
    if !value.is_finite() {
        return Err(cx.invalid(key, format!("must be a finite number, found {value}")));
    }
    Ok(value)
}

/// A whole number in the u32 range.
pub(super) fn unsigned(cx: &mut Ctx, key: &str, v: &Json) -> Result<u32> {
    let value = number_f64(cx, key, v)?;
    match value >= 0.0 && value <= f64::from(u32::MAX) && value.fract() == 0.0 {
        true => Ok(value as u32),
        false => Err(cx.invalid(
            key,
            format!("is {value}; it must be a whole number in [0, {}]", u32::MAX),
        )),
    }
}

/// The largest whole number every f64 below it holds exactly (2^53): JSON numbers are read as f64.
pub(super) const MAX_SEED: f64 = 9_007_199_254_740_992.0;

/// A whole number in [0, 2^53].
pub(super) fn seed(cx: &mut Ctx, key: &str, v: &Json) -> Result<u64> {
    let value = number_f64(cx, key, v)?;
    match (0.0..=MAX_SEED).contains(&value) && value.fract() == 0.0 {
        true => Ok(value as u64),
        false => Err(cx.invalid(
            key,
            format!("is {value}; it must be a whole number in [0, 2^53]"),
        )),
    }
}

/// An array of finite numbers, any length.
pub(super) fn numbers_f64(cx: &mut Ctx, key: &str, v: &Json) -> Result<Vec<f64>> {
    match v {
        Json::Arr(items) => items
            .iter()
            .enumerate()
            .map(|(i, item)| number_f64(cx, &format!("{key}[{i}]"), item))
            .collect(),
        other => Err(cx.wrong_type(key, "an array of numbers", other.describe())),
    }
}

pub(super) fn rgb_f64(cx: &mut Ctx, key: &str, v: &Json) -> Result<[f64; 3]> {
    match v {
        Json::Arr(items) if items.len() == 3 => Ok([
            number_f64(cx, &format!("{key}[0]"), &items[0])?,
            number_f64(cx, &format!("{key}[1]"), &items[1])?,
            number_f64(cx, &format!("{key}[2]"), &items[2])?,
        ]),
        other => Err(cx.wrong_type(key, "an array of 3 numbers", other.describe())),
    }
}

pub(super) fn vec2_f64(cx: &mut Ctx, key: &str, v: &Json) -> Result<[f64; 2]> {
    match v {
        Json::Arr(items) if items.len() == 2 => Ok([
            number_f64(cx, &format!("{key}[0]"), &items[0])?,
            number_f64(cx, &format!("{key}[1]"), &items[1])?,
        ]),
        other => Err(cx.wrong_type(key, "an array of 2 numbers", other.describe())),
    }
}

/// Reads what C#'s `ToString()` and hand edits produce: "1.5", "1.5f", "-2E-05", and "1,5" from a
/// decimal-comma locale (only when there is no '.', so "1,000.5" is not misread).
pub(super) fn parse_cs_float(s: &str) -> Option<f64> {
    let t = s.trim();
    let t = t.strip_suffix(['f', 'F']).unwrap_or(t);
    let t = if t.contains('.') {
        t.to_owned()
    } else {
        t.replacen(',', ".", 1)
    };
    t.parse().ok()
}

pub(super) fn vec3(cx: &mut Ctx, key: &str, v: &Json) -> Result<[f32; 3]> {
    match v {
        Json::Arr(items) if items.len() == 3 => {
            let mut out = [0.0; 3];
            for (i, item) in items.iter().enumerate() {
                out[i] = number(cx, &format!("{key}[{i}]"), item)?;
            }
            Ok(out)
        }
        other => Err(cx.wrong_type(key, "an array of 3 numbers", other.describe())),
    }
}

/// Parses one file and reads its top-level object with `body`, warning about keys it left.
pub(super) fn read<T>(
    bytes: &[u8],
    file: &Path,
    body: impl FnOnce(&mut Ctx, &mut Fields) -> Result<T>,
) -> Result<(T, Vec<Warning>)> {
    let root = parse_json(bytes, file)?;
    let mut cx = Ctx {
        file: file.to_owned(),
        warnings: Vec::new(),
    };
    let mut top = Fields::new(&mut cx, &root, "")?;
    let out = body(&mut cx, &mut top)?;
    top.finish(&mut cx);
    Ok((out, cx.warnings))
}

pub(super) fn parse_json(bytes: &[u8], file: &Path) -> Result<Json> {
    // Windows tools write a BOM; serde_json would reject it.
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(SceneError::Empty {
            file: file.to_owned(),
        });
    }
    serde_json::from_slice(bytes).map_err(|e| {
        let (line, column) = (e.line(), e.column());
        let full = e.to_string();
        let message = full
            .strip_suffix(&format!(" at line {line} column {column}"))
            .unwrap_or(&full)
            .to_owned();
        SceneError::Json {
            file: file.to_owned(),
            line,
            column,
            message,
        }
    })
}

/// A parsed JSON value whose objects keep their keys in file order (duplicates included).
pub(super) enum Json {
    Null,
    Bool(bool),
    Num(f64),
    Str(String),
    Arr(Vec<Json>),
    Obj(Vec<(String, Json)>),
}

impl Json {
    pub(super) fn describe(&self) -> String {
        match self {
            Json::Null => "null".into(),
            Json::Bool(_) => "a boolean".into(),
            Json::Num(_) => "a number".into(),
            Json::Str(_) => "a string".into(),
            Json::Arr(items) => format!("an array of {} items", items.len()),
            Json::Obj(_) => "an object".into(),
        }
    }
}

impl<'de> Deserialize<'de> for Json {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_any(JsonVisitor)
    }
}

pub(super) struct JsonVisitor;

impl<'de> Visitor<'de> for JsonVisitor {
    type Value = Json;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_unit<E>(self) -> std::result::Result<Json, E> {
        Ok(Json::Null)
    }
    fn visit_bool<E>(self, b: bool) -> std::result::Result<Json, E> {
        Ok(Json::Bool(b))
    }
    fn visit_i64<E>(self, n: i64) -> std::result::Result<Json, E> {
        Ok(Json::Num(n as f64))
    }
    fn visit_u64<E>(self, n: u64) -> std::result::Result<Json, E> {
        Ok(Json::Num(n as f64))
    }
    fn visit_f64<E>(self, n: f64) -> std::result::Result<Json, E> {
        Ok(Json::Num(n))
    }
    fn visit_str<E>(self, s: &str) -> std::result::Result<Json, E> {
        Ok(Json::Str(s.to_owned()))
    }
    fn visit_string<E>(self, s: String) -> std::result::Result<Json, E> {
        Ok(Json::Str(s))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<Json, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element()? {
            items.push(item);
        }
        Ok(Json::Arr(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<Json, A::Error> {
        let mut entries = Vec::new();
        while let Some(entry) = map.next_entry()? {
            entries.push(entry);
        }
        Ok(Json::Obj(entries))
    }
}

/// The file being read and the warnings gathered so far.
pub(super) struct Ctx {
    pub(super) file: PathBuf,
    warnings: Vec<Warning>,
}

impl Ctx {
    pub(super) fn warn(&mut self, message: String) {
        self.warnings.push(Warning {
            file: self.file.clone(),
            message,
        });
    }
    pub(super) fn missing(&self, key: &str) -> SceneError {
        SceneError::Missing {
            file: self.file.clone(),
            key: key.to_owned(),
        }
    }
    pub(super) fn wrong_type(
        &self,
        key: &str,
        expected: &'static str,
        found: String,
    ) -> SceneError {
        SceneError::WrongType {
            file: self.file.clone(),
            key: key.to_owned(),
            expected,
            found,
        }
    }
    pub(super) fn invalid(&self, key: &str, problem: String) -> SceneError {
        SceneError::Invalid {
            file: self.file.clone(),
            key: key.to_owned(),
            problem,
        }
    }
}

/// One JSON object being read: keys are taken out as they are read, and those left at the end are
/// warned about, so an unknown key is never silently dropped.
pub(super) struct Fields<'j> {
    /// Dotted key path of this object ("" at the top level).
    pub(super) path: String,
    entries: Vec<(&'j str, &'j Json)>,
}

impl<'j> Fields<'j> {
    pub(super) fn new(cx: &mut Ctx, v: &'j Json, path: &str) -> Result<Self> {
        let Json::Obj(pairs) = v else {
            return Err(match path {
                "" => SceneError::NotAnObject {
                    file: cx.file.clone(),
                    found: v.describe(),
                },
                _ => cx.wrong_type(path, "an object", v.describe()),
            });
        };
        let mut entries: Vec<(&str, &Json)> = Vec::with_capacity(pairs.len());
        for (key, value) in pairs {
            // The original's JSON library kept the last of duplicate keys; do the same, but say so.
            match entries.iter_mut().find(|e| e.0 == key) {
                Some(entry) => {
                    cx.warn(format!(
                        "duplicate key {:?}, the last one is used",
                        join(path, key)
                    ));
                    entry.1 = value;
                }
                None => entries.push((key, value)),
            }
        }
        Ok(Self {
            path: path.to_owned(),
            entries,
        })
    }

    pub(super) fn take(&mut self, key: &str) -> Option<(String, &'j Json)> {
        let i = self.entries.iter().position(|e| e.0 == key)?;
        Some((join(&self.path, key), self.entries.remove(i).1))
    }

    /// Takes every remaining entry as (full key path, key, value), for objects used as maps.
    pub(super) fn drain(&mut self) -> impl Iterator<Item = (String, &'j str, &'j Json)> + use<'j> {
        let path = self.path.clone();
        std::mem::take(&mut self.entries)
            .into_iter()
            .map(move |(k, v)| (join(&path, k), k, v))
    }

    pub(super) fn opt<T>(
        &mut self,
        cx: &mut Ctx,
        key: &str,
        read: fn(&mut Ctx, &str, &Json) -> Result<T>,
    ) -> Result<Option<T>> {
        self.take(key)
            .map(|(path, v)| read(cx, &path, v))
            .transpose()
    }

    /// The key's value, or `default` where the file leaves it out.
    pub(super) fn or<T>(
        &mut self,
        cx: &mut Ctx,
        key: &str,
        read: fn(&mut Ctx, &str, &Json) -> Result<T>,
        default: T,
    ) -> Result<T> {
        Ok(self.opt(cx, key, read)?.unwrap_or(default))
    }

    pub(super) fn req<T>(
        &mut self,
        cx: &mut Ctx,
        key: &str,
        read: fn(&mut Ctx, &str, &Json) -> Result<T>,
    ) -> Result<T> {
        self.opt(cx, key, read)?
            .ok_or_else(|| cx.missing(&join(&self.path, key)))
    }

    /// Reads a nested object with `read`, then warns about whatever keys it left.
    pub(super) fn section<T>(
        &mut self,
        cx: &mut Ctx,
        key: &str,
        read: impl FnOnce(&mut Ctx, &mut Fields<'j>) -> Result<T>,
    ) -> Result<Option<T>> {
        let Some((path, v)) = self.take(key) else {
            return Ok(None);
        };
        let mut inner = Fields::new(cx, v, &path)?;
        let out = read(cx, &mut inner)?;
        inner.finish(cx);
        Ok(Some(out))
    }

    pub(super) fn finish(self, cx: &mut Ctx) {
        for (key, _) in self.entries {
            cx.warn(format!("unknown key {:?} ignored", join(&self.path, key)));
        }
    }
}

pub(super) fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}
