//! Hash maps and sets for the geometry's keys (vertex indices, edges, coordinates' bits):
//! the standard ones with foldhash's fixed hasher in place of the randomly seeded
//! SipHash, which spent a tenth of a drafted bangle's build hashing small integers. Its
//! order is the same from run to run, as SipHash's was not.

/// A hash map with the fast fixed hasher.
pub(crate) type HashMap<K, V> = std::collections::HashMap<K, V, foldhash::fast::FixedState>;

/// A hash set with the fast fixed hasher.
pub(crate) type HashSet<K> = std::collections::HashSet<K, foldhash::fast::FixedState>;
