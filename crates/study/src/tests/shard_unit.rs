//! Unit tests of `shard`.

use super::*;

#[test]
fn parse_and_partition() {
    assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 2, count: 3 });
    for bad in ["0/3", "4/3", "1/0", "x/2", "3", "-1/2"] {
        assert!(Shard::parse(bad).is_err(), "{bad}");
    }
    // every position in exactly one shard, sizes within one
    for n in 1..6 {
        let shards: Vec<Shard> = (1..=n).map(|i| Shard { index: i, count: n }).collect();
        let mut sizes = vec![0; n];
        for pos in 0..23 {
            let owners: Vec<_> = shards.iter().filter(|s| s.contains(pos)).collect();
            assert_eq!(owners.len(), 1);
            sizes[owners[0].index - 1] += 1;
        }
        let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
        assert!(hi - lo <= 1, "{sizes:?}");
    }
}
