//! An OBJ file's face indices checked before it is parsed. The parser
//! (`tobj`) reads an index 0, which OBJ does not have, as no index at all,
//! so a face with a normal index 0 drops the file's normals without a word,
//! and a relative index reaching back past the first element becomes an
//! index near `usize::MAX`, which it overflows on.

/// What face indices refer to, in the order of their `v/vt/vn` fields.
const KINDS: [(&str, &str, &str); 3] = [
    ("v", "vertex", "vertices"),
    ("vt", "uv", "uvs"),
    ("vn", "normal", "normals"),
];

/// The first face index of the OBJ `text` that refers to nothing, as a
/// sentence naming its line: 0; a relative one (−1 the last element so
/// far) past the first; or one past the file's elements (given before or
/// after the face, as the parser allows). Indices that are not integers
/// are left to the parser.
pub(super) fn check_face_indices(text: &str) -> Result<(), String> {
    let mut so_far = [0usize; 3];
    // Indices past the elements given so far: checked at the end.
    let mut ahead: Vec<(usize, usize, usize)> = Vec::new();
    for (line, words) in text.lines().map(str::split_whitespace).enumerate() {
        let mut words = words;
        let first = words.next();
        if let Some(kind) = KINDS.iter().position(|(tag, ..)| Some(*tag) == first) {
            so_far[kind] += 1;
            continue;
        }
        if first != Some("f") {
            continue;
        }
        for corner in words {
            for (kind, field) in corner.split('/').enumerate().take(KINDS.len()) {
                let Ok(index) = field.parse::<isize>() else {
                    continue;
                };
                let (_, one, many) = KINDS[kind];
                let count = so_far[kind];
                let line = line + 1;
                if index == 0 {
                    return Err(format!(
                        "line {line}: index 0 (OBJ counts from 1, or back from -1)"
                    ));
                }
                if index < 0 && index.unsigned_abs() > count {
                    let what = if count == 1 { one } else { many };
                    return Err(format!(
                        "line {line}: index {index} reaches back past the first of the \
                         {count} {what} before it"
                    ));
                }
                if index > 0 && index.unsigned_abs() > count {
                    ahead.push((line, kind, index.unsigned_abs()));
                }
            }
        }
    }
    match ahead
        .into_iter()
        .find(|&(_, kind, index)| index > so_far[kind])
    {
        Some((line, kind, index)) => {
            let (_, one, many) = KINDS[kind];
            let count = so_far[kind];
            let what = if count == 1 { one } else { many };
            Err(format!(
                "line {line}: index {index}, but the file has {count} {what}"
            ))
        }
        None => Ok(()),
    }
}
