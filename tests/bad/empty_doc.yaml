# nothing but a comment and a document marker
---
