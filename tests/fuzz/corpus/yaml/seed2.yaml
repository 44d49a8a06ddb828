stages:
  a: &x {run: smooth_volume, inputs: {volume: b.volume}}
  b: {run: smooth_volume, inputs: {volume: a.volume}, params: {sigma: .inf}}
