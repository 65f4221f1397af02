# expect: the document must be a map
- swarm
- mission
