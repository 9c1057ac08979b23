import json
t=json.load(open('/tmp/pace/ticks7.json'))
s0,w0=t[0]
e=[(s-s0-5*(w-w0), s-s0, w-w0) for s,w in t]
bad=[x for x in e if abs(x[0])>0.02]
print(len(e), "bad", len(bad), "span", e[-1][2])
prev=None
for x in bad:
    if prev is None or x[2]-prev>0.2: print(f"wall {x[2]:.3f} sim {x[1]:.3f} err {x[0]*1000:.1f} ms(sim)")
    prev=x[2]
gaps=sorted(((t[i+1][1]-t[i][1]), t[i][0]-s0) for i in range(len(t)-1))[-8:]
print("largest arrival gaps (wall s, at sim s):", [(round(g,4), round(s,2)) for g,s in gaps])
