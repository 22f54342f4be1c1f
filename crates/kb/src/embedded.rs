//! The shipped knowledge base, embedded at build time by build.rs from rules/ and taxonomy/.

include!(concat!(env!("OUT_DIR"), "/embedded_kb.rs"));

#[cfg(test)]
mod tests {
    #[test]
    fn table_is_sorted_and_relative() {
        let paths: Vec<&str> = super::FILES.iter().map(|(p, _)| *p).collect();
        let mut sorted = paths.clone();
        sorted.sort();
        assert_eq!(paths, sorted);
        assert!(
            paths
                .iter()
                .all(|p| p.starts_with("rules/") || p.starts_with("taxonomy/"))
        );
    }
}
