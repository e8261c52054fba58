name: t
---
name: u
