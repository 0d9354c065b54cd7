// keeps lib/src/scene from being empty
