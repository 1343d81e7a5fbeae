//! What a JSON text will cost once parsed, estimated from the text before the parse, so a
//! small file of empty objects (`"nodes":[{},{},…]`, 3 bytes each, a few hundred bytes each
//! once parsed) is charged to the budget before serde allocates it.
//!
//! The cost of parsed JSON follows its *values*, not its length: an object becomes a struct
//! or a map, an array a vector, each element a value, while a string (a base64 buffer
//! embedded in a glTF) costs about its own length. So the estimate counts structural
//! characters — `{`, `[` and `,` outside strings — each at a per-kind price, plus the text
//! itself for the strings.

/// Prices of one parsed JSON value of each kind, in bytes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct JsonPrices {
    pub object: u64,
    pub array: u64,
    /// Per element after the first of an array or object (one per comma).
    pub element: u64,
}

/// glTF's documents: a `Node` or `Accessor` struct of gltf-json with its `Option`s and
/// `Vec`s is about 250 bytes; twice that, since the geometry census walks the nodes again.
pub(crate) const GLTF: JsonPrices = JsonPrices {
    object: 512,
    array: 64,
    element: 48,
};

/// `serde_json::Value` trees (GeoJSON): 32 bytes a value, a map or vector's spare capacity
/// and its keys' strings.
pub(crate) const VALUE_TREE: JsonPrices = JsonPrices {
    object: 256,
    array: 64,
    element: 64,
};

/// Bytes the parsed form of `text` may take: the text (its strings) plus the price of every
/// object, array and element.
pub(crate) fn parsed_bytes(text: &[u8], prices: JsonPrices) -> u64 {
    let (mut objects, mut arrays, mut commas) = (0u64, 0u64, 0u64);
    let mut in_string = false;
    let mut escaped = false;
    for &b in text {
        if in_string {
            match (escaped, b) {
                (true, _) => escaped = false,
                (false, b'\\') => escaped = true,
                (false, b'"') => in_string = false,
                _ => {}
            }
            continue;
        }
        match b {
            b'"' => in_string = true,
            b'{' => objects += 1,
            b'[' => arrays += 1,
            b',' => commas += 1,
            _ => {}
        }
    }
    (text.len() as u64)
        .saturating_add(objects.saturating_mul(prices.object))
        .saturating_add(arrays.saturating_mul(prices.array))
        .saturating_add(commas.saturating_mul(prices.element))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_objects_cost_far_more_than_their_text() {
        let mut text = String::from("{\"nodes\":[");
        text += &vec!["{}"; 10_000].join(",");
        text += "]}";
        let cost = parsed_bytes(text.as_bytes(), GLTF);
        assert!(cost > 150 * text.len() as u64, "{cost} for {}", text.len());
    }

    #[test]
    fn strings_cost_their_length_whatever_they_hold() {
        // A base64 buffer with braces and commas inside the string: not structure.
        let inner = "{,[".repeat(100_000);
        let text = format!("{{\"uri\":\"{inner}\\\"{inner}\"}}");
        let cost = parsed_bytes(text.as_bytes(), GLTF);
        assert!(
            cost < text.len() as u64 + 2 * 1024,
            "{cost} for {}",
            text.len()
        );
    }
}
