name: t
---
%Ñ