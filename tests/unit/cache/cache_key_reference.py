# Independent reimplementation of sfx::cache_key (framework/src/cache/cache_key.cpp), written from
# its specification, that produced the reference digests in test_cache_key.cpp. The digest names
# cache entries on disk, so it must never change; run `python3 cache_key_reference.py` to
# regenerate the table. The last line checks the FNV-1a core against the published test vectors
# (cbf29ce484222325, af63dc4c8601ec8c, 85944171f73967e8).
M=(1<<64)-1
def rotl(x,r): return ((x<<r)|(x>>(64-r)))&M
K1=0x9e3779b97f4a7c15; K2=0xc2b2ae3d27d4eb4f; K3=0x165667b19e3779f9
def aval(x):
    x^=x>>30; x=(x*0xbf58476d1ce4e5b9)&M; x^=x>>27; x=(x*0x94d049bb133111eb)&M; x^=x>>31; return x
def fnv(b):
    h=0xcbf29ce484222325
    for c in b: h=((h^c)*0x100000001b3)&M
    return h
def scr(w): return (rotl((w*K2)&M,31)*K1)&M
def mix(b,seed):
    n=len(b); h=seed^((n*K3)&M); i=0
    while i+8<=n:
        h^=scr(int.from_bytes(b[i:i+8],'little')); h=(rotl(h,27)*K1+K3)&M; i+=8
    if i<n:
        h^=scr(int.from_bytes(b[i:],'little')); h=(rotl(h,23)*K2+K1)&M
    return aval(h)
def key(parts):
    e=b''.join(len(p).to_bytes(8,'little')+p for p in parts)
    return '%016x%016x'%(aval(fnv(e)), mix(e,0x5346582d6b657931))
for parts in [[], [b''], [b'abc'], [b'ab',b'c'], [b'mesh-17.off', b'f3-geodesic', b'samples=64'], [b'x'*1000]]:
    print(parts if len(parts)==0 or len(parts[0])<100 else '[x*1000]', key(parts))
print(hex(fnv(b'')), hex(fnv(b'a')), hex(fnv(b'foobar')))
