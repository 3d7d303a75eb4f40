# The reference digests of test_cache_key.cpp, computed outside sfx: the length-prefixed encoding
# of cache_key() (framework/include/sfx/cache.hpp), hashed by the xxh128sum command (Debian package
# xxhash, a tool for this script only). The digest names cache entries on disk, so it changes only
# together with DescriptorCache::kSchemaVersion. Run `python3 cache_key_reference.py` to print the table;
# the last line checks xxh128sum against XXH3-128 of the empty input, 99aa06d3014798d86001c324468d497f.
import subprocess
def xxh128(b): return subprocess.run(['xxh128sum', '-'], input=b, capture_output=True, check=True).stdout.split()[0].decode()
def key(parts): return xxh128(b''.join(len(p).to_bytes(8, 'little') + p for p in parts))
for parts in [[], [b''], [b'abc'], [b'ab', b'c'], [b'mesh-17.off', b'f3-geodesic', b'samples=64'], [b'x' * 1000]]:
    print(parts if len(parts) == 0 or len(parts[0]) < 100 else '[x*1000]', key(parts))
print(xxh128(b''), xxh128(b'a'))
