# A long inventory run: scan points on both levels of three shelf aisles of a small
# warehouse, in three priority classes (urgent, normal, background). The racks between
# the aisles are boxes.
cfplan: 1
name: inventory
vehicle: cf21
limits: {velocity: 1.2, acceleration: 2.5}
workspace: {min: [-1, -1, 0], max: [13, 9, 3]}
start: {position: [0, 0, 0.4]}
finish: start
waypoints:
  - {id: s01, position: [1.0, 0.5, 0.8], priority: 2}
  - {id: s02, position: [1.0, 0.5, 1.8], priority: 3}
  - {id: s03, position: [2.0, 0.5, 1.3], priority: 1}
  - {id: s04, position: [3.0, 0.5, 0.8], priority: 2}
  - {id: s05, position: [3.0, 0.5, 1.8], priority: 3}
  - {id: s06, position: [4.0, 0.5, 1.3], priority: 1}
  - {id: s07, position: [5.0, 0.5, 0.8], priority: 2}
  - {id: s08, position: [5.0, 0.5, 1.8], priority: 3}
  - {id: s09, position: [6.0, 0.5, 1.3], priority: 1}
  - {id: s10, position: [7.0, 0.5, 0.8], priority: 2}
  - {id: s11, position: [7.0, 0.5, 1.8], priority: 3}
  - {id: s12, position: [8.0, 0.5, 1.3], priority: 1}
  - {id: s13, position: [9.0, 0.5, 0.8], priority: 2}
  - {id: s14, position: [9.0, 0.5, 1.8], priority: 3}
  - {id: s15, position: [10.0, 0.5, 1.3], priority: 1}
  - {id: s16, position: [11.0, 0.5, 0.8], priority: 2}
  - {id: s17, position: [11.0, 0.5, 1.8], priority: 3}
  - {id: s18, position: [1.0, 1.5, 1.0], priority: 1}
  - {id: s19, position: [4.0, 1.5, 1.0], priority: 3}
  - {id: s20, position: [7.0, 1.5, 1.0], priority: 2}
  - {id: s21, position: [10.0, 1.5, 1.0], priority: 1}
  - {id: s22, position: [1.0, 3.5, 0.8], priority: 2}
  - {id: s23, position: [1.0, 3.5, 1.8], priority: 3}
  - {id: s24, position: [2.0, 3.5, 1.3], priority: 1}
  - {id: s25, position: [3.0, 3.5, 0.8], priority: 2}
  - {id: s26, position: [3.0, 3.5, 1.8], priority: 3}
  - {id: s27, position: [4.0, 3.5, 1.3], priority: 1}
  - {id: s28, position: [5.0, 3.5, 0.8], priority: 2}
  - {id: s29, position: [5.0, 3.5, 1.8], priority: 3}
  - {id: s30, position: [6.0, 3.5, 1.3], priority: 1}
  - {id: s31, position: [7.0, 3.5, 0.8], priority: 2}
  - {id: s32, position: [7.0, 3.5, 1.8], priority: 3}
  - {id: s33, position: [8.0, 3.5, 1.3], priority: 1}
  - {id: s34, position: [9.0, 3.5, 0.8], priority: 2}
  - {id: s35, position: [9.0, 3.5, 1.8], priority: 3}
  - {id: s36, position: [10.0, 3.5, 1.3], priority: 1}
  - {id: s37, position: [11.0, 3.5, 0.8], priority: 2}
  - {id: s38, position: [11.0, 3.5, 1.8], priority: 3}
  - {id: s39, position: [1.0, 4.5, 1.0], priority: 1}
  - {id: s40, position: [4.0, 4.5, 1.0], priority: 3}
  - {id: s41, position: [7.0, 4.5, 1.0], priority: 2}
  - {id: s42, position: [10.0, 4.5, 1.0], priority: 1}
  - {id: s43, position: [1.0, 6.5, 0.8], priority: 2}
  - {id: s44, position: [1.0, 6.5, 1.8], priority: 3}
  - {id: s45, position: [2.0, 6.5, 1.3], priority: 1}
  - {id: s46, position: [3.0, 6.5, 0.8], priority: 2}
  - {id: s47, position: [3.0, 6.5, 1.8], priority: 3}
  - {id: s48, position: [4.0, 6.5, 1.3], priority: 1}
  - {id: s49, position: [5.0, 6.5, 0.8], priority: 2}
  - {id: s50, position: [5.0, 6.5, 1.8], priority: 3}
  - {id: s51, position: [6.0, 6.5, 1.3], priority: 1}
  - {id: s52, position: [7.0, 6.5, 0.8], priority: 2}
  - {id: s53, position: [7.0, 6.5, 1.8], priority: 3}
  - {id: s54, position: [8.0, 6.5, 1.3], priority: 1}
  - {id: s55, position: [9.0, 6.5, 0.8], priority: 2}
  - {id: s56, position: [9.0, 6.5, 1.8], priority: 3}
  - {id: s57, position: [10.0, 6.5, 1.3], priority: 1}
  - {id: s58, position: [11.0, 6.5, 0.8], priority: 2}
  - {id: s59, position: [11.0, 6.5, 1.8], priority: 3}
  - {id: s60, position: [1.0, 7.5, 1.0], priority: 1}
  - {id: s61, position: [4.0, 7.5, 1.0], priority: 3}
  - {id: s62, position: [7.0, 7.5, 1.0], priority: 2}
  - {id: s63, position: [10.0, 7.5, 1.0], priority: 1}
obstacles:
  - {id: rack-1, box: {center: [6.0, 2.0, 1.1], size: [10.0, 0.6, 2.2]}}
  - {id: rack-2, box: {center: [6.0, 5.0, 1.1], size: [10.0, 0.6, 2.2]}}
  - {id: rack-3, box: {center: [6.0, 8.0, 1.1], size: [10.0, 0.6, 2.2]}}
solver:
  seed: 7
  tsp: {time_limit: 3.0}
output:
  directory: out/inventory
