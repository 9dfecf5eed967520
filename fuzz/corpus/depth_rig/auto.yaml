%YAML:1.0
---
volume: { auto: nearest, size: 0.32 }
depth_cameras:
   - name: d0
     image_size: [640, 480]
     K: !!opencv-matrix {rows: 3, cols: 3, dt: d, data: [476.007, 0., 313.683, 0., 476.007, 242.755, 0., 0., 1.]}
     depth_scale: 0.000125
     depth: "%d.png"
