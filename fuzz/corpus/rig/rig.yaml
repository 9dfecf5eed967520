%YAML:1.0
---
up: [0., 0., 1.]
volume:
   min: [-1.2, -1.2, 0.0]
   max: [1.2, 1.2, 2.2]
silhouette_threshold: 127
frames: "0:3"
cameras:
   - name: cam00
     image_size: [640, 480]
     K: !!opencv-matrix {rows: 3, cols: 3, dt: d, data: [500., 0., 320., 0., 500., 240., 0., 0., 1.]}
     dist: !!opencv-matrix {rows: 1, cols: 5, dt: d, data: [0.1, 0., 0., 0., 0.]}
     R: !!opencv-matrix {rows: 3, cols: 1, dt: d, data: [0.1, 0.2, 0.3]}
     t: !!opencv-matrix {rows: 3, cols: 1, dt: d, data: [0., 0., 3.]}
     silhouettes: "cam00/%06d.png"
   - name: cam01
     image_size: [640, 480]
     P: !!opencv-matrix {rows: 3, cols: 4, dt: d, data: [1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 3.]}
     silhouettes: "cam01/%06d.png"
