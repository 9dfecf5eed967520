%YAML:1.0
---
up: [0., -1., 0.]
volume: { min: [-0.3, -0.3, 0.2], max: [0.3, 0.3, 0.8] }
depth_cameras:
   - name: d0
     image_size: [640, 480]
     K: !!opencv-matrix {rows: 3, cols: 3, dt: d, data: [476.007, 0., 313.683, 0., 476.007, 242.755, 0., 0., 1.]}
     depth_scale: 0.000125
     depth_range: [0.2, 0.8]
     thickness: 0.05
     depth: "%d.png"
