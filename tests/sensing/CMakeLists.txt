# tests for sensing
