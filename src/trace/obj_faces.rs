//! An OBJ file's faces checked before it is parsed. The parser
//! (`tobj`) reads an index 0, which OBJ does not have, as no index at all,
//! so a face with a normal index 0 drops the file's normals without a word,
//! and a relative index reaching back past the first element becomes an
//! index near `usize::MAX`, which it overflows on. A face whose corners
//! give normals (or uvs) at some corners only, or a face that gives none
//! where others do, makes the loader compute every normal (or drop every
//! uv), losing the file's own without a word: both are refused too.

/// What face indices refer to, in the order of their `v/vt/vn` fields.
const KINDS: [(&str, &str, &str); 3] = [
    ("v", "vertex", "vertices"),
    ("vt", "uv", "uvs"),
    ("vn", "normal", "normals"),
];

/// The first face of the OBJ `text` that refers to nothing, or that gives
/// uvs or normals unlike its own corners or the first face, as a sentence
/// naming its line. An index refers to nothing where it is 0, relative
/// (−1 the last element so far) past the first, or past the file's
/// elements (given before or after the face, as the parser allows).
/// Indices that are not integers are left to the parser.
pub(super) fn check_faces(text: &str) -> Result<(), String> {
    let mut so_far = [0usize; 3];
    // The first face's line and which of uvs and normals it gives.
    let mut first_face: Option<(usize, [bool; 2])> = None;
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
        let corners: Vec<&str> = words.collect();
        let gives = given_per_face(line + 1, &corners)?;
        match first_face {
            None => first_face = Some((line + 1, gives)),
            Some((first_line, first_gives)) => {
                if let Some(kind) = (0..2).find(|&k| gives[k] != first_gives[k]) {
                    let many = KINDS[kind + 1].2;
                    let (without, with) = if gives[kind] {
                        (first_line, line + 1)
                    } else {
                        (line + 1, first_line)
                    };
                    return Err(format!(
                        "line {without}: the face gives no {many}, but the face on line \
                         {with} does: give {many} at every face or at none"
                    ));
                }
            }
        }
        for corner in corners {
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

/// Whether the face of `corners` on `line` gives uvs and whether it gives
/// normals, or a sentence where some of its corners give them and others
/// do not.
fn given_per_face(line: usize, corners: &[&str]) -> Result<[bool; 2], String> {
    let mut gives = [false; 2];
    for (kind, gives) in gives.iter_mut().enumerate() {
        let gives_field = |corner: &&str| {
            corner
                .split('/')
                .nth(kind + 1)
                .is_some_and(|f| !f.is_empty())
        };
        let count = corners.iter().filter(|corner| gives_field(corner)).count();
        if count > 0 && count < corners.len() {
            let (_, one, many) = KINDS[kind + 1];
            let what = if count == 1 { one } else { many };
            return Err(format!(
                "line {line}: the face gives {count} {what} for its {} corners: give \
                 every corner one or none",
                corners.len()
            ));
        }
        *gives = count > 0;
    }
    Ok(gives)
}
