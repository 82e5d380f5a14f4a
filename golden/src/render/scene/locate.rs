//! The line of a key in a scene file, so that an error can name it.

/// The line of `key` (a serde path like `object[1].material.ks`) in the TOML text, found by
/// walking the table headers.
pub(super) fn locate(text: &str, key: &str) -> Option<usize> {
    let mut parts: Vec<(String, Option<usize>)> = Vec::new();
    for seg in key.split('.') {
        match seg.split_once('[') {
            Some((name, rest)) => parts.push((name.to_string(), rest.trim_end_matches(']').parse().ok())),
            None => parts.push((seg.to_string(), None)),
        }
    }
    let leaf = parts.pop()?.0;
    // The table the key lives in, e.g. "object" #1, then "object.material".
    let mut table = String::new();
    let mut index = None;
    for (name, idx) in &parts {
        if !table.is_empty() {
            table.push('.');
        }
        table.push_str(name);
        if idx.is_some() {
            index = *idx;
        }
    }
    let array_name = parts.iter().find(|p| p.1.is_some()).map(|p| p.0.clone());
    let mut seen = -1i64;
    let mut current: String;
    let mut in_target = table.is_empty();
    let mut fallback = None;
    for (n, line) in text.lines().enumerate() {
        let l = line.trim();
        if let Some(h) = l.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
            current = h.trim().to_string();
            if Some(&current) == array_name.as_ref() {
                seen += 1;
            }
        } else if let Some(h) = l.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
            current = h.trim().to_string();
        } else {
            let (k, _) = l.split_once('=').unwrap_or(("", ""));
            if k.trim() == leaf || k.trim().trim_matches('"') == leaf {
                if in_target {
                    return Some(n + 1);
                }
            }
            // A key inside an inline table of the target (e.g. cordic = { iters = 9 }).
            if in_target && l.contains(&format!("{leaf} =")) {
                fallback = fallback.or(Some(n + 1));
            }
            continue;
        }
        in_target = current == table && (index.is_none() || seen == index.unwrap_or(0) as i64);
        if in_target && table.is_empty() {
            in_target = false;
        }
        if !in_target && current.split('.').next() == table.split('.').next() && parts.len() > 1 {
            // Sub-table of the indexed array element: [object.material] after the right [[object]].
            in_target = current == table && seen == index.unwrap_or(0) as i64;
        }
        if in_target {
            fallback = fallback.or(Some(n + 1));
        }
    }
    if table.is_empty() {
        return text.lines().position(|l| l.trim_start().starts_with(&format!("{leaf} ")) || l.trim_start().starts_with(&format!("{leaf}="))).map(|n| n + 1);
    }
    fallback
}
