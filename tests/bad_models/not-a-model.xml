<?xml version="1.0"?>
<project name="x"/>
