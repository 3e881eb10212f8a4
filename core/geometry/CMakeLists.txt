# module geometry
