%YAML:1.0
---`volume: { auto nea: nearest ,{ize: 0.32 }
d:
   - nam%YAMLe: d0 K: !!imaa:1.