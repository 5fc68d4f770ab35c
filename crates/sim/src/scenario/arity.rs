//! Arrays written longer than their key holds: serde reads a fixed-size array such as a
//! vertex `[x, y]` from its first elements and would silently drop the rest (`[1, 2, 3]`), so
//! the file as written is compared with what was read.

use super::check::Problem;
use serde::Serialize;
use serde_json::Value as Read;
use toml::Value as Written;

/// Refuses the first array of `src` that holds more elements than `config` (what was read
/// from `src`) kept there.
pub fn check_lengths<T: Serialize>(src: &str, config: &T) -> Result<(), Problem> {
    let (Ok(written), Ok(read)) = (src.parse::<toml::Table>(), serde_json::to_value(config)) else {
        return Ok(());
    };
    let mut path = String::new();
    compare_table(&written, &read, &mut path)
}

fn compare_table(written: &toml::Table, read: &Read, path: &mut String) -> Result<(), Problem> {
    let Read::Object(read) = read else {
        return Ok(());
    };
    for (key, w) in written {
        if let Some(r) = read.get(key) {
            let len = path.len();
            if !path.is_empty() {
                path.push('.');
            }
            path.push_str(key);
            compare(w, r, path)?;
            path.truncate(len);
        }
    }
    Ok(())
}

fn compare(written: &Written, read: &Read, path: &mut String) -> Result<(), Problem> {
    match (written, read) {
        (Written::Table(w), r) => compare_table(w, r, path),
        (Written::Array(w), Read::Array(r)) => {
            if w.len() > r.len() {
                return Err(Problem {
                    key: format!("{path}[{}]", r.len()),
                    message: format!(
                        "an array of {} elements is not allowed here: give exactly {}",
                        w.len(),
                        r.len()
                    ),
                    fallback: Some(path.clone()),
                });
            }
            for (i, (w, r)) in w.iter().zip(r).enumerate() {
                let len = path.len();
                path.push_str(&format!("[{i}]"));
                compare(w, r, path)?;
                path.truncate(len);
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize, serde::Deserialize)]
    struct Arena {
        polygons: Vec<Vec<[f64; 2]>>,
    }

    #[test]
    fn a_third_coordinate_is_found() {
        let src = "polygons = [[[0.0, 0.0], [1.0, 0.0, 5.0], [0.0, 1.0]]]\n";
        let read: Arena = toml::from_str(src).unwrap();
        let p = check_lengths(src, &read).unwrap_err();
        assert_eq!(p.key, "polygons[0][1][2]");
        let src = "polygons = [[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]]\n";
        let read: Arena = toml::from_str(src).unwrap();
        assert!(check_lengths(src, &read).is_ok());
    }
}
